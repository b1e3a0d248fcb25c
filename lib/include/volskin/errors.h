// Typed errors. InputError is the user's fault (bad file, bad option) and maps
// to exit code 2; everything else is ours and maps to exit code 1.
#pragma once

#include <stdexcept>
#include <string>

namespace volskin {

/// A problem with the input: names the file, the glTF field path and the problem,
/// e.g. "walk.gltf: skins[0].joints[3]: node 42 does not exist (17 nodes)".
class InputError : public std::runtime_error {
public:
  InputError(std::string file, std::string field, std::string problem)
      : std::runtime_error(compose(file, field, problem)), file_(std::move(file)),
        field_(std::move(field)), problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

private:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& problem) {
    std::string s = file;
    if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
    return s + (s.empty() ? "" : ": ") + problem;
  }
  std::string file_, field_, problem_;
};

/// An option out of range, named in library terms (e.g. "fps",
/// "correction.max_change"): front ends map the name to their own spelling
/// (the CLI's "--fps"). An InputError with an empty file.
class OptionError : public InputError {
public:
  OptionError(std::string option, std::string problem) : InputError("", option, std::move(problem)) {}
  const std::string& option() const { return field(); }
};

/// Writing output failed (unwritable folder, full disk). Also exit code 2: the
/// user can fix it.
class OutputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The caller asked the bake to stop (BakeOptions::cancel). Frames already
/// written are complete; nothing partial is left.
class Interrupted : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

}  // namespace volskin
