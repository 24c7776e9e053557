#pragma once
// The one place where this library touches GSL's process-wide error handler.
//
// GSL's default handler aborts the process. ensure_gsl_handler_off() turns it off once per process
// (std::call_once); from then on every GSL call made by this library checks its return status
// (check_gsl) and turns a failure into a GslError exception or a status in a result struct.
// Note: the setting is process-wide, so other GSL users in the same process also get status
// returns instead of aborts after the first call into this library.
#include <string>

#include "curve.hpp"

namespace vem::analysis {

struct GslError : AnalysisError {
  GslError(const std::string& what, int status);
  int status;
};

void ensure_gsl_handler_off();

// Throws GslError("<what>: <gsl_strerror(status)>") unless status == GSL_SUCCESS.
void check_gsl(int status, const char* what);

}  // namespace vem::analysis
