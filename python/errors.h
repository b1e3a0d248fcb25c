// volskin's errors as Python exceptions: volskin.Error (the base), InputError
// (with .file, .field, .problem), OptionError (an InputError with .option),
// LimitError, OutputError, InternalError; Interrupted becomes KeyboardInterrupt.
// Each carries the library's one-line message.
#pragma once

#include <pybind11/pybind11.h>

namespace volskin_py {

/// Creates the exception classes in `m` and registers the translator.
void register_errors(pybind11::module_& m);

}  // namespace volskin_py
