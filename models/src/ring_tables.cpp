#include "ringguard/models/ring_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace ringguard::models {

namespace {

AxisView axis(const std::vector<double>& v, const char* name, const char* unit) noexcept {
  bool uniform = v.size() >= 2;
  if (uniform) {
    const double d = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
    for (std::size_t i = 1; i < v.size() && uniform; ++i) {
      uniform = std::abs(v[i] - (v.front() + d * static_cast<double>(i))) <= 1e-12 * std::abs(d);
    }
  }
  return {std::span<const double>(v), uniform, name, unit, {}, {}, 0.0};
}

FaceTableView face_view(const RingTables::Face& f) noexcept {
  return {axis(f.film, "ln(h/sigma-1)", "1"),
          axis(f.supply, "(psi-psi_det)/(1-psi_det)", "1"),
          axis(f.gas, "g/N", "1"),
          axis(f.squeeze, "c/(a+|c|)", "1"),
          std::span<const float>(f.values),
          std::span<const double>(f.inlet),
          std::span<const double>(f.detach)};
}

// Cell of x on an axis: lower node index i (0 … n−2), weight w ∈ [0, 1] of node i+1 and the
// derivative dw/dx (0 where x is clamped). A one-node axis gives i = 0, w = 0.
struct Cell {
  int i;
  double w;
  double dw;
};

[[gnu::always_inline]] inline Cell locate(const AxisView& a, double x) noexcept {
  const int n = static_cast<int>(a.nodes.size());
  if (n < 2) return {0, 0.0, 0.0};
  const double* v = a.nodes.data();
  if (!(x > v[0])) return {0, 0.0, 0.0};  // also NaN → clamped low
  if (!(x < v[n - 1])) return {n - 2, 1.0, 0.0};
  if (a.uniform) {  // one division (or none, AxisLookup): the cell width is the axis's
    const double inv = a.inv_width.empty() ? (n - 1) / (v[n - 1] - v[0]) : a.inv_width[0];
    const int i = std::min(static_cast<int>((x - v[0]) * inv), n - 2);
    return {i, (x - v[i]) * inv, inv};
  }
  // The last node ≤ x (v[0] < x < v[n−1] here).
  int i = 0;
  if (!a.index.empty()) {  // from the cell of x's bin's lower edge to x's
    const int bins = static_cast<int>(a.index.size());
    i = a.index[std::min(static_cast<int>((x - v[0]) * a.index_scale), bins - 1)];
    while (i > 0 && v[i] > x) --i;  // only if the bin's rounding put x just below its edge
    while (i < n - 2 && v[i + 1] <= x) ++i;
  } else {
    // The count of interior nodes ≤ x. The compares are independent of each other (a
    // bisection's are a chain of dependent loads), branch-free, two per vector; the face axes
    // this serves have 17 and 25 nodes.
    using D2 = double __attribute__((vector_size(16)));
    using L2 = long long __attribute__((vector_size(16)));
    const D2 xx = {x, x};
    L2 count = {0, 0};
    int k = 1;
    for (; k + 1 < n - 1; k += 2) {
      D2 vk;
      std::memcpy(&vk, v + k, sizeof vk);
      count -= vk <= xx;  // −1 where true
    }
    i = static_cast<int>(count[0] + count[1]);
    for (; k < n - 1; ++k) i += v[k] <= x ? 1 : 0;
  }
  const double inv_d = a.inv_width.empty() ? 1.0 / (v[i + 1] - v[i]) : a.inv_width[i];
  return {i, (x - v[i]) * inv_d, inv_d};
}

}  // namespace

AxisLookup::AxisLookup(const AxisView& a) {
  const std::size_t n = a.nodes.size();
  if (n < 2) return;
  const double* v = a.nodes.data();
  if (a.uniform) {
    inv_width = {static_cast<double>(n - 1) / (v[n - 1] - v[0])};  // as locate()
    return;
  }
  inv_width.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) inv_width[i] = 1.0 / (v[i + 1] - v[i]);
  const int bins = static_cast<int>(std::min<std::size_t>(16 * (n - 1), 1024));
  index_scale = bins / (v[n - 1] - v[0]);
  index.resize(static_cast<std::size_t>(bins));
  int i = 0;
  for (int b = 0; b < bins; ++b) {
    const double edge = v[0] + b / index_scale;
    while (i < static_cast<int>(n) - 2 && v[i + 1] <= edge) ++i;
    index[static_cast<std::size_t>(b)] = i;
  }
}

void AxisLookup::attach(AxisView& a) const noexcept {
  a.inv_width = inv_width;
  a.index = index;
  a.index_scale = index_scale;
}

RingTablesView RingTables::view() const noexcept {
  RingTablesView v;
  v.upstroke = face_view(upstroke);
  v.downstroke = face_view(downstroke);
  v.asperity = {asperity_lambda0,
                asperity_dlambda,
                std::span<const double>(asperity_ln_N_per_m),
                true,
                "1",
                "N/m"};
  v.viscosity = {
      viscosity_T0_K, viscosity_dT_K, std::span<const double>(viscosity_ln_Pa_s), true, "K",
      "Pa s"};
  v.evaporation = {evaporation_T0_K,
                   evaporation_dT_K,
                   std::span<const double>(evaporation_ln_m_per_s),
                   true,
                   "K",
                   "m/s"};
  v.sigma_m = sigma_m;
  v.width_m = width_m;
  v.curvature_per_m = curvature_per_m;
  v.below_ring_factor = below_ring_factor;
  v.boundary_friction = boundary_friction;
  v.regime_share = regime_share;
  return v;
}

std::size_t RingTables::bytes() const noexcept {
  std::size_t n =
      asperity_ln_N_per_m.size() + viscosity_ln_Pa_s.size() + evaporation_ln_m_per_s.size();
  for (const Face* f : {&upstroke, &downstroke}) {
    n += f->film.size() + f->supply.size() + f->gas.size() + f->squeeze.size() + f->inlet.size() +
         f->detach.size() + f->values.size() / 2;  // float values: half a double each
  }
  return n * sizeof(double);
}

std::vector<double> uniform_nodes(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(std::max(n, 1)));
  if (n <= 1) {
    v[0] = hi;
    return v;
  }
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * i / (n - 1);
  v.back() = hi;
  return v;
}

std::vector<double> cubic_nodes(int k_max) {
  std::vector<double> v(static_cast<std::size_t>(k_max) + 1);
  for (int k = 0; k <= k_max; ++k) {
    const double t = static_cast<double>(k) / k_max;
    v[k] = t * t * t;
  }
  return v;
}

std::vector<double> signed_cubic_nodes(int j_max) {
  std::vector<double> v(2 * static_cast<std::size_t>(j_max) + 1);
  for (int j = -j_max; j <= j_max; ++j) {
    const double t = static_cast<double>(j) / j_max;
    v[j + j_max] = t * t * t;
  }
  return v;
}

namespace {

// Offsets (in values) of the upper corner along each face axis; 0 on a one-node axis, so the
// upper corner is the lower one (weight and derivative 0 there, see locate()).
struct FaceCorners {
  std::size_t base;             // index of the lower corner (iX, iη, iG, iŜ), in nodes
  std::size_t ox, or_, og, os;  // upper-corner offsets, in nodes
};

inline FaceCorners face_corners(const FaceTableView& t, const Cell& cx, const Cell& cr,
                                const Cell& cg, const Cell& cs) noexcept {
  const std::size_t nr = t.supply.nodes.size();
  const std::size_t ng = t.gas.nodes.size();
  const std::size_t ns = t.squeeze.nodes.size();
  FaceCorners k{};
  k.base = ((static_cast<std::size_t>(cx.i) * nr + static_cast<std::size_t>(cr.i)) * ng +
            static_cast<std::size_t>(cg.i)) *
               ns +
           static_cast<std::size_t>(cs.i);
  k.os = ns > 1 ? 1 : 0;
  k.og = ng > 1 ? ns : 0;
  k.or_ = nr > 1 ? ng * ns : 0;
  k.ox = t.film.nodes.size() > 1 ? nr * ng * ns : 0;
  return k;
}

// The four quantities of one table node as one single-precision vector (GCC/Clang vector
// extension: one SSE register on x86-64; element-wise +, −, × with a scalar broadcast).
using Quad = float __attribute__((vector_size(16)));
static_assert(kFaceQuantities == 4 && sizeof(Quad) == kFaceQuantities * sizeof(float));

inline Quad load_quad(const float* p) noexcept {
  Quad q;
  std::memcpy(&q, p, sizeof q);
  return q;
}

// Multilinear interpolation of the 16 corners as a tree of linear interpolations, the last
// axis (Ŝ) first: each level halves the corners and carries the partial derivatives along the
// axes already reduced. Identical to Σ_corners Π w · f up to rounding. The table holds single
// precision (6e-8 relative) and the tree runs in it, the four quantities of a node side by side
// in one vector (15 vector interpolations for the values, the partials alongside; the double
// tree this replaces took ~18 % of an estimator step). Its rounding — up to ~3·10⁻⁶ of the
// load, ~10⁻⁷ of a cell's largest value; a partial that is small against its cell loses its
// digits — is below the local balance's tolerance (10⁻⁵ of F_R) and the interpolation error,
// but not below what the ring's stiff bending modes amplify (×~250, ring_estimator.cpp step
// (a)) against the coupling tolerance (10⁻⁴): over the benchmark's cycle it raises the coupled
// iterations per step 0.30 → 0.36. Measured there, it is still the cheapest of three: mean /
// median coupled step 21.6 / 15.7 µs in single precision, 22.4 / 16.2 with the load's tree in
// double beside it (0.32 iterations), 23.3 / 16.7 all in double (two quantities per vector).
FaceSample face_at(const FaceTableView& t, const Cell& cx, const Cell& cr, const Cell& cg,
                   const Cell& cs) noexcept {
  const FaceCorners k = face_corners(t, cx, cr, cg, cs);
  const float* v = t.values.data();
  constexpr std::size_t kq = kFaceQuantities;
  const auto ws = static_cast<float>(cs.w), wg = static_cast<float>(cg.w);
  const auto wr = static_cast<float>(cr.w), wx = static_cast<float>(cx.w);
  // Level Ŝ: 8 (X, η, G) corners, and the Ŝ differences.
  Quad q8[8], ds8[8];
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t n0 =
            k.base + (a != 0 ? k.ox : 0) + (b != 0 ? k.or_ : 0) + (c != 0 ? k.og : 0);
        const Quad f0 = load_quad(v + n0 * kq);
        const Quad f1 = load_quad(v + (n0 + k.os) * kq);
        const int j = (a * 2 + b) * 2 + c;
        ds8[j] = f1 - f0;
        q8[j] = f0 + ws * ds8[j];
      }
    }
  }
  // Level G: 4 (X, η) corners.
  Quad q4[4], ds4[4], dg4[4];
  for (std::size_t j = 0; j < 4; ++j) {
    dg4[j] = q8[2 * j + 1] - q8[2 * j];
    q4[j] = q8[2 * j] + wg * dg4[j];
    ds4[j] = ds8[2 * j] + wg * (ds8[2 * j + 1] - ds8[2 * j]);
  }
  // Level η: 2 X corners.
  Quad q2[2], ds2[2], dg2[2], dr2[2];
  for (std::size_t j = 0; j < 2; ++j) {
    dr2[j] = q4[2 * j + 1] - q4[2 * j];
    q2[j] = q4[2 * j] + wr * dr2[j];
    ds2[j] = ds4[2 * j] + wr * (ds4[2 * j + 1] - ds4[2 * j]);
    dg2[j] = dg4[2 * j] + wr * (dg4[2 * j + 1] - dg4[2 * j]);
  }
  // Level X.
  const Quad dx = q2[1] - q2[0];
  const Quad q = q2[0] + wx * dx;
  const Quad ds = ds2[0] + wx * (ds2[1] - ds2[0]);
  const Quad dg = dg2[0] + wx * (dg2[1] - dg2[0]);
  const Quad dr = dr2[0] + wx * (dr2[1] - dr2[0]);
  FaceSample out;
  for (std::size_t i = 0; i < kq; ++i) {
    out.q[i] = q[i];
    out.d_dS[i] = static_cast<double>(ds[i]) * cs.dw;
    out.d_dG[i] = static_cast<double>(dg[i]) * cg.dw;
    out.d_deta[i] = static_cast<double>(dr[i]) * cr.dw;
    out.d_dX[i] = static_cast<double>(dx[i]) * cx.dw;
  }
  return out;
}

// Trilinear (X, G, Ŝ) column, same tree.
ColumnSample column_at(const FaceTableView& t, const double* v, const Cell& cx, const Cell& cg,
                       const Cell& cs) noexcept {
  const std::size_t ng = t.gas.nodes.size();
  const std::size_t ns = t.squeeze.nodes.size();
  const std::size_t base =
      (static_cast<std::size_t>(cx.i) * ng + static_cast<std::size_t>(cg.i)) * ns +
      static_cast<std::size_t>(cs.i);
  const std::size_t os = ns > 1 ? 1 : 0;
  const std::size_t og = ng > 1 ? ns : 0;
  const std::size_t ox = t.film.nodes.size() > 1 ? ng * ns : 0;
  double f4[4], ds4[4];
  for (int a = 0; a < 2; ++a) {
    for (int c = 0; c < 2; ++c) {
      const double* p = v + base + (a != 0 ? ox : 0) + (c != 0 ? og : 0);
      const int j = a * 2 + c;
      f4[j] = p[0] + cs.w * (p[os] - p[0]);
      ds4[j] = p[os] - p[0];
    }
  }
  double f2[2], ds2[2], dg2[2];
  for (std::size_t j = 0; j < 2; ++j) {
    f2[j] = f4[2 * j] + cg.w * (f4[2 * j + 1] - f4[2 * j]);
    ds2[j] = ds4[2 * j] + cg.w * (ds4[2 * j + 1] - ds4[2 * j]);
    dg2[j] = f4[2 * j + 1] - f4[2 * j];
  }
  ColumnSample out;
  out.value = f2[0] + cx.w * (f2[1] - f2[0]);
  out.d_dS = (ds2[0] + cx.w * (ds2[1] - ds2[0])) * cs.dw;
  out.d_dG = (dg2[0] + cx.w * (dg2[1] - dg2[0])) * cg.dw;
  out.d_dX = (f2[1] - f2[0]) * cx.dw;
  return out;
}

}  // namespace

FaceSample sample_face(const FaceTableView& t, double X, double eta, double G,
                       double S_hat) noexcept {
  FaceSample out = face_at(t, locate(t.film, X), locate(t.supply, eta), locate(t.gas, G),
                           locate(t.squeeze, S_hat));
  out.out_of_range = !(X >= t.film.nodes.front() && X <= t.film.nodes.back());
  return out;
}

ColumnSample sample_column(const FaceTableView& t, std::span<const double> column, double X,
                           double G, double S_hat) noexcept {
  return column_at(t, column.data(), locate(t.film, X), locate(t.gas, G), locate(t.squeeze, S_hat));
}

TableValue sample_uniform(const UniformTableView& t, double x) noexcept {
  TableValue out;
  const int n = static_cast<int>(t.values.size());
  if (n == 0 || std::isnan(x)) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    return {kNaN, kNaN, true};
  }
  if (n == 1) return {t.log_values ? std::exp(t.values[0]) : t.values[0], 0.0, true};
  const double s = (x - t.x0) / t.dx;
  double y = 0.0, dy = 0.0;
  if (!(s >= 0.0)) {
    y = t.values[0];
    out.out_of_range = true;
  } else if (!(s <= n - 1)) {
    y = t.values[n - 1];
    out.out_of_range = true;
  } else {
    const int i = std::min(static_cast<int>(s), n - 2);
    const double w = s - i;
    y = t.values[i] + w * (t.values[i + 1] - t.values[i]);
    dy = (t.values[i + 1] - t.values[i]) / t.dx;
  }
  if (t.log_values) {
    out.value = std::exp(y);
    out.d_dx = out.value * dy;
  } else {
    out.value = y;
    out.d_dx = dy;
  }
  return out;
}

TableValue asperity_load(const RingTablesView& t, double h_m) noexcept {
  TableValue out;
  if (!(t.sigma_m > 0.0)) return out;
  const auto& a = t.asperity;
  const int n = static_cast<int>(a.values.size());
  if (n < 2) return out;
  const double lambda = h_m / t.sigma_m;
  const double s = (lambda - a.x0) / a.dx;
  if (s > n - 1) return out;  // beyond the table: the section's F_a is 0 there
  int i = 0;
  double w = 0.0;
  if (s < 0.0) {
    i = 0;
    w = s;  // continue the first interval's slope in ln F_a
    out.out_of_range = true;
  } else {
    i = std::min(static_cast<int>(s), n - 2);
    w = s - i;
  }
  const double slope = (a.values[i + 1] - a.values[i]) / a.dx;  // d ln F_a / dλ
  out.value = std::exp(a.values[i] + w * (a.values[i + 1] - a.values[i]));
  out.d_dx = out.value * slope / t.sigma_m;
  return out;
}

namespace {

// reduced_section() in three phases, so that reduced_sections() can run each over a batch of
// nodes before the next: (1) the asperity load, the load scales and the coordinates (X, G, Ŝ);
// (2) their cells and, where a supply limits the section, the supply coordinate η; (3) the
// face tree and the outputs. One evaluation is a chain of ~200 dependent cycles (log, the
// divisions, the cell search, the corner loads, the tree) of ~880 instructions, more than the
// out-of-order window holds, so consecutive whole evaluations do not overlap; a phase of one
// node is a fraction of that, and the phases of the nodes of a batch overlap each other. The
// operations are those of one evaluation in the same order: a batch gives every node the bits
// a single call gives it.
struct Lane {
  const FaceTableView* face;
  bool done;  // the result is complete after phase 1 (h ≤ σ) or 2 (detached)
  bool down;
  double h, u, a, da, dcs, n_src, inv_n, dn, X, dX, G, dG, S, dS, eta, deta;
  Cell cx, cg, cs, cr;
};

// Phase 1: everything up to the coordinates (X, G, Ŝ) of the face table.
[[gnu::always_inline]] inline void section_scales(const RingTablesView& t, const NodeConditions& c,
                                                  double h_m, Lane& l,
                                                  ReducedSection& out) noexcept {
  out = ReducedSection{};
  const TableValue asp = asperity_load(t, h_m);
  out.load_asperity_N_per_m = asp.value;
  out.d_load_d_h = asp.d_dx;
  out.d_asperity_d_h = asp.d_dx;
  const double sigma = t.sigma_m;
  l.h = h_m;
  l.done = sigma > 0.0 && h_m <= sigma;
  if (l.done) {  // φx = 0: asperities only, no attached film
    out.x1_over_b = 1.0;
    return;
  }
  l.down = c.ring_velocity_m_per_s > 0.0;
  const FaceTableView& face = l.down ? t.downstroke : t.upstroke;
  l.face = &face;
  l.u = std::abs(c.ring_velocity_m_per_s);
  const double mu = c.viscosity_Pa_s;
  double hdot = c.squeeze_rate_m_per_s, dhdot = 0.0;
  if (c.time_step_s > 0.0) {
    hdot = (h_m - c.previous_h_min_m) / c.time_step_s;
    dhdot = 1.0 / c.time_step_s;
  }
  // Load scales (file comment): a = μU/(αh), c = μḣ/(αh)^{3/2}, g = p_top·b.
  const double ah = t.curvature_per_m * h_m;
  const double inv_ah = 1.0 / ah;
  const double inv_sq = inv_ah / std::sqrt(ah);
  const double inv_h = 1.0 / h_m;  // divisions are the evaluation's dearest operations
  l.a = mu * l.u * inv_ah;
  l.da = -l.a * inv_h;
  double cs = mu * hdot * inv_sq;
  const double dcs = -1.5 * cs * inv_h + mu * dhdot * inv_sq;
  l.dcs = dcs;
  const double g = c.pressure_top_Pa * t.width_m;
  // |c| has a kink at ḣ = 0; at N = 0 (no source at all) take the approach side, the one on
  // which a squeeze film carries load (and that the load balance moves to).
  double sgn = cs > 0.0 ? 1.0 : -1.0;
  double rest = l.a + std::abs(cs);  // a + |c| = (1 − G)·N, formed without cancellation
  double n_src = rest + g;
  if (!(n_src > 0.0)) {
    cs = -0.0;
    sgn = -1.0;
    rest = 0.0;
    n_src = 0.0;
  }
  l.n_src = n_src;
  l.dn = l.da + sgn * dcs;
  const double dist = h_m / sigma - 1.0;
  l.X = sigma > 0.0 ? std::log(dist) : face.film.nodes.back();
  l.dX = sigma > 0.0 ? 1.0 / (h_m - sigma) : 0.0;
  l.G = 0.0;
  l.dG = 0.0;
  l.S = -1.0;
  l.dS = 0.0;
  l.inv_n = n_src > 0.0 ? 1.0 / n_src : 0.0;
  if (n_src > 0.0) {
    const double inv_n = l.inv_n;
    l.G = g * inv_n;
    l.dG = -l.G * l.dn * inv_n;
    if (rest > 0.0) {
      const double inv_rest = 1.0 / rest;
      l.S = cs * inv_rest;
      l.dS = (dcs - l.S * (l.da + sgn * dcs)) * inv_rest;
    } else {
      l.S = 0.0;
    }
  }
}

// Phase 2: the cells of (X, G, Ŝ) and the supply coordinate η (its cell too).
[[gnu::always_inline]] inline void section_cells(const RingTablesView& t, const NodeConditions& c,
                                                 Lane& l, ReducedSection& out) noexcept {
  const FaceTableView& face = *l.face;
  // Supply coordinate ψ = U·h̄/q_fl with μq_fl = N·h·f_in and μU = a·α·h:
  // ψ = (a/N)·α·h̄/f_in. Flooded (ψ = 1) when the supply covers the flooded film's intake.
  // Then η = (ψ − ψ_det)/(1 − ψ_det); below ψ_det the film detaches.
  l.eta = 1.0;
  l.deta = 0.0;
  // The (X, G, Ŝ) cells are shared by the two columns and the face table.
  l.cx = locate(face.film, l.X);
  l.cg = locate(face.gas, l.G);
  l.cs = locate(face.squeeze, l.S);
  const bool starving = !l.down && l.u > 0.0 && c.supplied_film_m > 0.0 &&
                        std::isfinite(c.supplied_film_m) && l.n_src > 0.0;
  if (starving) {
    const double inv_n = l.inv_n;
    const ColumnSample in = column_at(face, face.flooded_inlet.data(), l.cx, l.cg, l.cs);
    const double share = l.a * inv_n;
    const double dshare = (l.da - share * l.dn) * inv_n;
    const double k = t.curvature_per_m * c.supplied_film_m;
    const double dfin = in.d_dX * l.dX + in.d_dG * l.dG + in.d_dS * l.dS;
    const double sk = share * k;
    const double dsk = dshare * k;
    if (sk > 0.0) {  // w = 1/ψ = f_in/(share·k), smooth through f_in = 0
      const double inv_sk = 1.0 / sk;
      out.supply_limited = true;
      out.supply_w = in.value * inv_sk;
      out.d_supply_w_d_h = (dfin - out.supply_w * dsk) * inv_sk;
    }
    if (in.value > 0.0) {
      const double inv_in = 1.0 / in.value;
      const double psi = sk * inv_in;
      if (psi < 1.0) {
        const double dpsi = (dsk - psi * dfin) * inv_in;
        const ColumnSample det = column_at(face, face.detach_psi.data(), l.cx, l.cg, l.cs);
        const double pd = std::clamp(det.value, 0.0, 1.0 - 1e-9);
        const double dpd =
            pd == det.value ? det.d_dX * l.dX + det.d_dG * l.dG + det.d_dS * l.dS : 0.0;
        out.detach_psi = pd;
        out.d_detach_psi_d_h = dpd;
        if (psi < pd) {  // no attached film carries the supply: asperities only
          out.detached = true;
          out.x1_over_b = 1.0;
          l.done = true;
          return;
        }
        const double inv_span = 1.0 / (1.0 - pd);
        l.eta = (psi - pd) * inv_span;
        l.deta = (dpsi - dpd + l.eta * dpd) * inv_span;
      }
    }
  }
  l.cr = locate(face.supply, l.eta);
}

// Phase 3: the face tree and the outputs.
[[gnu::always_inline]] inline void section_outputs(const Lane& l, ReducedSection& out) noexcept {
  const FaceTableView& face = *l.face;
  const FaceSample fs = face_at(face, l.cx, l.cr, l.cg, l.cs);
  out.out_of_range = !(l.X >= face.film.nodes.front() && l.X <= face.film.nodes.back());
  // d q/dh of each face quantity along the coordinates' h-derivatives.
  double dq[kFaceQuantities];
  for (std::size_t k = 0; k < kFaceQuantities; ++k) {
    dq[k] = fs.d_dX[k] * l.dX + fs.d_deta[k] * l.deta + fs.d_dG[k] * l.dG + fs.d_dS[k] * l.dS;
  }
  const double n_src = l.n_src, dn = l.dn, a = l.a, h_m = l.h;
  const double f = fs.q[kLoad];
  out.load_hydro_N_per_m = n_src * f;
  double d_hydro = 0.0;
  if (n_src > 0.0) {
    d_hydro = dn * f + n_src * dq[kLoad];
  } else {
    d_hydro = -std::abs(l.dcs) * f;  // approach side of the kink, N = −c
  }
  out.d_load_d_h += d_hydro;
  if (l.u > 0.0) {
    out.friction_viscous_N_per_m = n_src * fs.q[kFriction];
    out.d_friction_d_h = n_src > 0.0 ? dn * fs.q[kFriction] + n_src * dq[kFriction] : 0.0;
  }
  out.x1_over_b = std::clamp(fs.q[kAttach], 0.0, 1.0);
  out.d_x1_d_h = fs.q[kAttach] > 0.0 && fs.q[kAttach] < 1.0 ? dq[kAttach] : 0.0;
  if (a > 0.0 && fs.q[kFilmLeft] > 0.0) {  // film_left = f_q·L, L = h·N/a
    const double inv_a = 1.0 / a;
    const double l_m = h_m * n_src * inv_a;
    const double dl = (n_src + h_m * dn) * inv_a - l_m * l.da * inv_a;
    out.film_left_m = fs.q[kFilmLeft] * l_m;
    out.d_film_left_d_h = dq[kFilmLeft] * l_m + fs.q[kFilmLeft] * dl;
  }
}

}  // namespace

void reduced_sections(const RingTablesView& t, std::span<const NodeConditions> c,
                      std::span<const double> h_m, std::span<ReducedSection> out,
                      std::span<const int> nodes) noexcept {
  constexpr int kBatch = 32;
  const int count = static_cast<int>(nodes.size());
  Lane lanes[kBatch];
  for (int j0 = 0; j0 < count; j0 += kBatch) {
    const int m = std::min(kBatch, count - j0);
    const int* idx = nodes.data() + j0;
    for (int k = 0; k < m; ++k) {
      const auto i = static_cast<std::size_t>(idx[k]);
      section_scales(t, c[i], h_m[i], lanes[k], out[i]);
    }
    for (int k = 0; k < m; ++k) {
      const auto i = static_cast<std::size_t>(idx[k]);
      if (!lanes[k].done) section_cells(t, c[i], lanes[k], out[i]);
    }
    for (int k = 0; k < m; ++k) {
      if (!lanes[k].done) section_outputs(lanes[k], out[static_cast<std::size_t>(idx[k])]);
    }
  }
}

ReducedSection reduced_section(const RingTablesView& t, const NodeConditions& c,
                               double h_m) noexcept {  // a batch of one
  ReducedSection out;
  const int node = 0;
  reduced_sections(t, {&c, 1}, {&h_m, 1}, {&out, 1}, {&node, 1});
  return out;
}

}  // namespace ringguard::models
