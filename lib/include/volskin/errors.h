// Typed errors, all derived from volskin::Error: catching it catches
// everything the library throws but std::bad_alloc. InputError is the user's
// fault (bad file, bad option) and maps to exit code 2; OutputError (cannot
// write) to 2 too; InternalError (ours) to 1.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace volskin {

/// The base of every error the library throws (InputError, OptionError,
/// LimitError, OutputError, Interrupted, InternalError).
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A bug in volskin or in a library it uses, not the caller's input: a broken
/// internal invariant (CGAL and the fast exact volume disagree), a writer used
/// out of order, a dependency's own exception (its message kept as is).
class InternalError : public Error {
public:
  using Error::Error;
};

/// A problem with the input: names the file, the glTF field path and the problem,
/// e.g. "walk.gltf: skins[0].joints[3]: node 42 does not exist (17 nodes)".
/// The field and the problem are kept to one line of at most kMaxFieldText /
/// kMaxProblemText characters (control characters become spaces, the rest is cut
/// with "..."), so that echoing a name, a uri or a parser's text from a
/// malformed file never makes a message of kilobytes.
class InputError : public Error {
public:
  static constexpr size_t kMaxFieldText = 160, kMaxProblemText = 320;

  InputError(std::string file, std::string field, std::string problem)
      : InputError(Parts{std::move(file), one_line(field, kMaxFieldText), one_line(problem, kMaxProblemText)}) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

  /// `s` on one line, at most `max` characters (cut with "...").
  static std::string one_line(const std::string& s, size_t max) {
    std::string out;
    for (char c : s) {
      if (out.size() >= max) {
        out.resize(max - 3);
        return out + "...";
      }
      out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  }

private:
  struct Parts {
    std::string file, field, problem;
  };
  explicit InputError(Parts p)
      : Error(compose(p.file, p.field, p.problem)), file_(std::move(p.file)),
        field_(std::move(p.field)), problem_(std::move(p.problem)) {}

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

/// The bake would go beyond one of BakeOptions' work limits (frames,
/// vertex-frames, output bytes, oracle part-frames): names the input file and,
/// in library terms, the option that sets the limit ("max_frames"), so that
/// front ends can say which of their flags raises it.
class LimitError : public InputError {
public:
  LimitError(std::string file, std::string field, std::string option, std::string problem)
      : InputError(std::move(file), std::move(field), std::move(problem)), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

private:
  std::string option_;
};

/// Writing output failed (unwritable folder, full disk). Also exit code 2: the
/// user can fix it.
class OutputError : public Error {
public:
  using Error::Error;
};

/// The caller asked the bake to stop (BakeOptions::cancel). Frames already
/// written are complete; nothing partial is left.
class Interrupted : public Error {
public:
  using Error::Error;
};

}  // namespace volskin
