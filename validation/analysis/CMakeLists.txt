# validation/analysis: curve analysis of CN(q) (inflection, the paper's fits, Eq. 1, Eq. 13,
# bootstrap over seeds). Plain structs in and out; no JSON here. See docs/curve-analysis.md.
add_library(vem_analysis STATIC
  band.cpp
  beta.cpp
  bootstrap.cpp
  curve.cpp
  fits.cpp
  gsl_guard.cpp
  inflection.cpp
  linear_lsq.cpp
  local_slope.cpp
  nlls.cpp
  phi_t.cpp
  pooled.cpp
  pspline.cpp
  segmented_fit.cpp
  sigmoid_fit.cpp
)
target_include_directories(vem_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_analysis PUBLIC GSL::gsl vem_dem PRIVATE Eigen3::Eigen)
