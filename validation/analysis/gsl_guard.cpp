#include "gsl_guard.hpp"

#include <mutex>

#include <gsl/gsl_errno.h>

namespace vem::analysis {

GslError::GslError(const std::string& what, int s) : AnalysisError(what), status(s) {}

void ensure_gsl_handler_off() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

void check_gsl(int status, const char* what) {
  if (status != GSL_SUCCESS)
    throw GslError(std::string(what) + ": " + gsl_strerror(status), status);
}

}  // namespace vem::analysis
