// GSL's error handler is off after the first call into the library: a GSL error is a status or
// an AnalysisError, never an abort.
#include <gtest/gtest.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_log.h>

#include "gsl_guard.hpp"

namespace vem::analysis {
namespace {

TEST(GslGuard, ErrorsBecomeStatusesAndExceptions) {
  ensure_gsl_handler_off();
  ensure_gsl_handler_off();  // idempotent
  gsl_sf_result r;
  const int status = gsl_sf_log_e(-1.0, &r);  // would abort under GSL's default handler
  EXPECT_EQ(status, GSL_EDOM);
  EXPECT_THROW(check_gsl(status, "log"), GslError);
  try {
    check_gsl(status, "log of -1");
  } catch (const GslError& e) {
    EXPECT_EQ(e.status, GSL_EDOM);
    EXPECT_NE(std::string(e.what()).find("log of -1"), std::string::npos);
  }
  EXPECT_NO_THROW(check_gsl(GSL_SUCCESS, "fine"));
}

}  // namespace
}  // namespace vem::analysis
