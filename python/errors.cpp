#include "errors.h"

#include <string>

#include "options.h"
#include "volskin/errors.h"

namespace py = pybind11;

namespace volskin_py {
namespace {

struct Types {
  PyObject *error = nullptr, *input = nullptr, *option = nullptr, *limit = nullptr, *output = nullptr,
           *internal = nullptr;
};
Types g_types;

PyObject* make_type(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string full = std::string("volskin.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference; so does g_types (never freed)
  Py_INCREF(type);
  return type;
}

// Raises `type(message)` with attributes set on the instance.
void raise(PyObject* type, const std::string& message, const py::dict& attributes) {
  py::object instance = py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", message.c_str()));
  if (!instance) return;  // the call's own error is set
  for (const auto& [k, v] : attributes) instance.attr(k) = v;
  PyErr_SetObject(type, instance.ptr());
}

void raise_input(PyObject* type, const volskin::InputError& e, const std::string& field, py::dict extra) {
  extra["file"] = e.file();
  extra["field"] = field;
  extra["problem"] = e.problem();
  std::string message = e.file();
  if (!field.empty()) message += (message.empty() ? "" : ": ") + field;
  raise(type, message + (message.empty() ? "" : ": ") + e.problem(), extra);
}

void translate(std::exception_ptr p) {
  try {
    std::rethrow_exception(p);
  } catch (const volskin::OptionError& e) {
    const std::string keyword = keyword_for_option(e.option());
    py::dict extra;
    extra["option"] = keyword;
    raise_input(g_types.option, e, keyword, extra);
  } catch (const volskin::LimitError& e) {
    py::dict extra;
    extra["option"] = e.option();
    raise_input(g_types.limit, e, e.field(), extra);
  } catch (const volskin::InputError& e) {
    raise_input(g_types.input, e, e.field(), py::dict());
  } catch (const volskin::OutputError& e) {
    raise(g_types.output, e.what(), py::dict());
  } catch (const volskin::Interrupted& e) {
    PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
  } catch (const volskin::InternalError& e) {
    raise(g_types.internal, e.what(), py::dict());
  } catch (const volskin::Error& e) {
    raise(g_types.error, e.what(), py::dict());
  }
}

}  // namespace

void register_errors(py::module_& m) {
  g_types.error = make_type(m, "Error", PyExc_RuntimeError, "The base of every error volskin raises.");
  g_types.input =
      make_type(m, "InputError", g_types.error,
                "Bad input: .file, .field (the glTF field path) and .problem; str() is the one-line message.");
  g_types.option = make_type(m, "OptionError", g_types.input,
                             "An option out of range or not one of its choices: .option names the keyword.");
  g_types.limit = make_type(m, "LimitError", g_types.input,
                            "Beyond a work limit (.option names the max_* keyword that raises it).");
  g_types.output = make_type(m, "OutputError", g_types.error, "Writing the output failed.");
  g_types.internal = make_type(m, "InternalError", g_types.error, "A bug in volskin or a library it uses.");
  py::register_exception_translator(translate);
}

}  // namespace volskin_py
