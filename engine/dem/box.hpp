#pragma once
// Periodic orthorhombic box [0, l_x) x [0, l_y) x [0, l_z) (cubic in the paper, Eq. 6).
//
// Minimum image is valid only while every interacting pair is closer than half an edge:
// r_i + r_j + skin < min(l)/2. `check_minimum_image` is called whenever radii change.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "double2.hpp"
#include "errors.hpp"
#include "vec3.hpp"

namespace vem::dem {

class PeriodicBox {
 public:
  PeriodicBox() = default;
  explicit PeriodicBox(Vec3 edges) : l_(edges), half_{edges.x / 2, edges.y / 2, edges.z / 2} {
    if (!(edges.x > 0 && edges.y > 0 && edges.z > 0))
      throw EngineError("PeriodicBox: every edge must be > 0");
  }
  static PeriodicBox cube(double edge) { return PeriodicBox({edge, edge, edge}); }

  const Vec3& edges() const { return l_; }
  const Vec3& halves() const { return half_; }  // l / 2, the minimum image's threshold
  double volume() const { return l_.x * l_.y * l_.z; }
  double min_edge() const { return std::min({l_.x, l_.y, l_.z}); }

  // Shortest image of a separation whose components lie in (-1.5 l, 1.5 l), which holds for
  // differences of wrapped positions. Written with branches (not round()) so that
  // min_image(-d) == -min_image(d) exactly: Newton's third law then holds to the last bit.
  Vec3 min_image(Vec3 d) const {
    d.x = fold(d.x, l_.x, half_.x);
    d.y = fold(d.y, l_.y, half_.y);
    d.z = fold(d.z, l_.z, half_.z);
    return d;
  }

  // Maps a position that moved by less than one edge since it was last wrapped back into the box.
  Vec3 wrap(Vec3 p) const {
    p.x = wrap1(p.x, l_.x);
    p.y = wrap1(p.y, l_.y);
    p.z = wrap1(p.z, l_.z);
    return p;
  }

#if defined(VEM_HAVE_DOUBLE2)
  // wrap1 lane by lane, x's lanes against the edges in l's: the same comparisons and the same
  // one subtraction or addition, so the same bits (the update's flat loop, integrator.hpp). The
  // shift is l where x >= l, -l where x < 0 and +0 elsewhere, and x - shift is the one
  // subtraction: x - (+0) is x (-0 included) and x - (-l) is x + l, bit for bit (IEEE 754
  // defines subtraction as the addition of the negation). Four fewer operations than two selects.
  static Double2 wrap_lanes(Double2 x, Double2 l) {
    const __m128d minus_l = _mm_xor_pd(l.v, _mm_set1_pd(-0.0));
    const __m128d shift = _mm_or_pd(_mm_and_pd(_mm_cmpge_pd(x.v, l.v), l.v),
                                    _mm_and_pd(_mm_cmplt_pd(x.v, _mm_setzero_pd()), minus_l));
    const __m128d once = _mm_sub_pd(x.v, shift);
    return Double2(_mm_andnot_pd(_mm_cmpge_pd(once, l.v), once));  // x + l rounded up to l: +0
  }

  // fold lane by lane: d - shift, the shift l where d > h, -l where d < -h and +0 elsewhere (the
  // same one subtraction or addition as fold's branches, so the same bits), branch-free: in the
  // force walk the pairs across a face come in no predictable order, and each cost a
  // misprediction. minus_h and minus_l are -h and -l (kept by the caller across a loop).
  static __m128d fold_lanes(__m128d d, __m128d l, __m128d h, __m128d minus_l, __m128d minus_h) {
    const __m128d shift = _mm_or_pd(_mm_and_pd(_mm_cmplt_pd(h, d), l), _mm_and_pd(_mm_cmplt_pd(d, minus_h), minus_l));
    return _mm_sub_pd(d, shift);
  }
#endif

  // Maps any finite position into the box (unwrapped coordinates from other codes, edited states).
  Vec3 wrap_any(Vec3 p) const {
    p.x = wrap1(p.x - l_.x * std::floor(p.x / l_.x), l_.x);
    p.y = wrap1(p.y - l_.y * std::floor(p.y / l_.y), l_.y);
    p.z = wrap1(p.z - l_.z * std::floor(p.z / l_.z), l_.z);
    return p;
  }

  // Throws MinimumImageViolation when 2 r_max + skin >= min(l)/2.
  void check_minimum_image(double r_max, double skin) const {
    const double reach = 2.0 * r_max + skin;
    if (reach >= min_edge() / 2) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "minimum image violated: 2 r_max + skin = " << reach << " m (r_max " << r_max
          << " m, skin " << skin << " m) must stay below half the smallest box edge, "
          << min_edge() / 2 << " m; use more particles (a larger box), smaller particles or a "
          << "smaller skin";
      throw MinimumImageViolation(msg.str());
    }
  }

 private:
  static double fold(double d, double l, double h) {
    if (d > h) return d - l;
    if (d < -h) return d + l;
    return d;
  }
  static double wrap1(double x, double l) {
    if (x >= l) x -= l;
    else if (x < 0) x += l;
    // x + l can round up to exactly l for tiny negative x.
    if (x >= l) x = 0.0;
    return x;
  }

  Vec3 l_{1, 1, 1};
  Vec3 half_{0.5, 0.5, 0.5};

};

}  // namespace vem::dem
