// swicp::Error -> swicp.Error (a RuntimeError, as swicp::Error is a std::runtime_error): the message is
// exactly the one line the command-line tools print, "<file>[:<line>]: <what went wrong>".
#include "swicp/core/error.hpp"

#include "bindings.hpp"

namespace swicp::python {

void bindErrors(py::module_& m) { py::register_exception<swicp::Error>(m, "Error", PyExc_RuntimeError); }

}  // namespace swicp::python
