#include "volskin/option_names.h"

namespace volskin {

const OptionNames<SkinningMethod>& option_names(SkinningMethod) {
  static const OptionNames<SkinningMethod> names = {
      {"lbs", SkinningMethod::Lbs}, {"dqs", SkinningMethod::Dqs}, {"cor", SkinningMethod::Cor}};
  return names;
}

const OptionNames<CorrectionMethod>& option_names(CorrectionMethod) {
  static const OptionNames<CorrectionMethod> names = {{"smooth", CorrectionMethod::Smooth},
                                                      {"axis", CorrectionMethod::Axis},
                                                      {"normal", CorrectionMethod::Normal},
                                                      {"none", CorrectionMethod::None}};
  return names;
}

const OptionNames<VolumeConstraint>& option_names(VolumeConstraint) {
  static const OptionNames<VolumeConstraint> names = {{"part", VolumeConstraint::Part},
                                                      {"region", VolumeConstraint::Region}};
  return names;
}

const OptionNames<Weighting>& option_names(Weighting) {
  static const OptionNames<Weighting> names = {{"joint", Weighting::Joint},
                                               {"uniform", Weighting::Uniform},
                                               {"attribute", Weighting::Attribute},
                                               {"joint*attribute", Weighting::JointTimesAttribute}};
  return names;
}

const OptionNames<ReferenceVolume>& option_names(ReferenceVolume) {
  static const OptionNames<ReferenceVolume> names = {{"scaled", ReferenceVolume::Scaled},
                                                     {"morphed", ReferenceVolume::Morphed},
                                                     {"bind", ReferenceVolume::Bind},
                                                     {"first-frame", ReferenceVolume::FirstFrame}};
  return names;
}

const OptionNames<ContactMode>& option_names(ContactMode) {
  static const OptionNames<ContactMode> names = {
      {"off", ContactMode::Off}, {"spare", ContactMode::Spare}, {"plane", ContactMode::Plane}};
  return names;
}

const OptionNames<ExactCheck>& option_names(ExactCheck) {
  static const OptionNames<ExactCheck> names = {
      {"fast", ExactCheck::Fast}, {"on", ExactCheck::Fast}, {"cgal", ExactCheck::Cgal}, {"off", ExactCheck::Off}};
  return names;
}

const OptionNames<MorphStorage>& option_names(MorphStorage) {
  static const OptionNames<MorphStorage> names = {
      {"sparse", MorphStorage::Sparse}, {"dense", MorphStorage::Dense}, {"smallest", MorphStorage::Smallest}};
  return names;
}

const OptionNames<VatEncoding>& option_names(VatEncoding) {
  static const OptionNames<VatEncoding> names = {{"offset", VatEncoding::Offset}, {"absolute", VatEncoding::Absolute}};
  return names;
}

const OptionNames<ExrPrecision>& option_names(ExrPrecision) {
  static const OptionNames<ExrPrecision> names = {{"half", ExrPrecision::Half}, {"float", ExrPrecision::Float}};
  return names;
}

}  // namespace volskin
