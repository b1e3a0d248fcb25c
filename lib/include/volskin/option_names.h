// The names of the options' values, as the CLI, the Python module and the
// options' JSON spell them ("lbs", "smooth", "first-frame", ...). The output
// formats' names are the registry's (FormatDescriptor::name).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "volskin/bake_options.h"

namespace volskin {

template <class E>
using OptionNames = std::vector<std::pair<const char*, E>>;

/// Every value of each enum with its name, the first name of a value being
/// the one written (ExactCheck::Fast is "fast", also read as "on").
const OptionNames<SkinningMethod>& option_names(SkinningMethod);
const OptionNames<CorrectionMethod>& option_names(CorrectionMethod);
const OptionNames<VolumeConstraint>& option_names(VolumeConstraint);
const OptionNames<Weighting>& option_names(Weighting);
const OptionNames<ReferenceVolume>& option_names(ReferenceVolume);
const OptionNames<ContactMode>& option_names(ContactMode);
const OptionNames<ExactCheck>& option_names(ExactCheck);
const OptionNames<MorphStorage>& option_names(MorphStorage);
const OptionNames<VatEncoding>& option_names(VatEncoding);
const OptionNames<ExrPrecision>& option_names(ExrPrecision);

/// The name of `value` ("" for a value without one). Throws nothing.
template <class E>
const char* option_name(E value) {
  for (const auto& [name, v] : option_names(E{}))
    if (v == value) return name;
  return "";
}

/// The value named `name`, or null. Throws nothing.
template <class E>
const E* find_option_value(const std::string& name) {
  for (const auto& entry : option_names(E{}))
    if (name == entry.first) return &entry.second;
  return nullptr;
}

/// The names of E's values, "a, b or c" (for messages). Throws nothing.
template <class E>
std::string option_name_list() {
  const auto& names = option_names(E{});
  std::string list;
  for (size_t i = 0; i < names.size(); ++i)
    list += std::string(i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i].first;
  return list;
}

}  // namespace volskin
