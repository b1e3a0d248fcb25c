// The Python keyword options -> volskin::BakeOptions: the CLI's option names
// (underscores for dashes), its defaults and its choices, checked by the
// library's own validate() so that the messages are the library's.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "volskin/bake.h"

namespace volskin_py {

/// What the Baker's keywords set: everything of a bake but where it writes.
/// Unknown keywords raise TypeError; a bad choice or value raises OptionError
/// naming the keyword ("mu: must be ...").
volskin::BakeOptions baker_options(const pybind11::kwargs& kw);

/// Baker.bake()'s own keywords (format, force, rig_targets, vat_*, report, frames, ...)
/// applied over `base`, with `output_dir`.
volskin::BakeOptions bake_call_options(volskin::BakeOptions base, const std::string& output_dir,
                                       const pybind11::kwargs& kw);

/// The keyword for a library option name ("correction.mu" -> "mu",
/// "correction.smooth_iterations" -> "smooth", "vat.max_width" -> "vat_max_width").
std::string keyword_for_option(const std::string& option);

/// The names Baker() takes, for its docstring.
std::string baker_keywords_doc();

}  // namespace volskin_py
