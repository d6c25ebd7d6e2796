#include "ccflutter/aero/airfoil_table.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::aero {

namespace {

// ---- validation --------------------------------------------------------------------------

void check_grid(const std::vector<double>& grid, const char* name, std::vector<std::string>& out) {
  if (grid.empty()) {
    out.push_back(fmt::format("{} grid is empty", name));
    return;
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!std::isfinite(grid[i])) {
      out.push_back(fmt::format("{} grid value {} at index {} is not finite", name, grid[i], i));
      return;
    }
    if (i > 0 && !(grid[i] > grid[i - 1])) {
      out.push_back(fmt::format("{} grid is not strictly increasing: {} at index {} follows {}",
                                name, grid[i], i, grid[i - 1]));
      return;
    }
  }
}

std::size_t cell_count(const AirfoilTable& t) {
  return t.alpha.size() * t.mach.size() * t.cmu.size();
}

void check_column(const AirfoilTable& t, const std::vector<double>& column, const char* name,
                  std::vector<std::string>& out) {
  const std::size_t expected = cell_count(t);
  if (column.size() != expected) {
    out.push_back(fmt::format("{} holds {} values, expected alpha x mach x cmu = {} x {} x {} = {}",
                              name, column.size(), t.alpha.size(), t.mach.size(), t.cmu.size(),
                              expected));
    return;
  }
  std::size_t bad = 0, first = 0;
  for (std::size_t n = 0; n < column.size(); ++n) {
    if (!std::isfinite(column[n]) && bad++ == 0) first = n;
  }
  if (bad == 0) return;
  const std::size_t nc = t.cmu.size(), nm = t.mach.size();
  out.push_back(fmt::format(
      "{} has {} non-finite value(s), the first ({}) at alpha {}, mach {}, cmu {}", name, bad,
      column[first], t.alpha[first / (nm * nc)], t.mach[(first / nc) % nm], t.cmu[first % nc]));
}

std::string joined_problems(const AirfoilTable& t) {
  std::string text;
  for (const auto& p : t.problems()) text += (text.empty() ? "" : "; ") + p;
  return text;
}

// ---- grid location -----------------------------------------------------------------------

/// Position of a value on a grid: lower node `i` and fraction `t` in [0, 1] of the cell.
/// S = Dual carries the derivative of the coordinate (zero where it is clamped).
template <class S>
struct GridPosition {
  std::size_t i = 0;
  S t = 0.0;
  S value = 0.0;  ///< the (possibly clamped) coordinate
};

template <class S>
GridPosition<S> locate(const std::vector<double>& grid, S coordinate, const char* quantity,
                       const AirfoilTable& table, bool& clamped) {
  const double value = ccflutter::value(coordinate);
  if (!std::isfinite(value)) {
    throw Error(
        fmt::format("airfoil table '{}': {} {} is not finite", table.name, quantity, value));
  }
  const double lo = grid.front(), hi = grid.back();
  // Round-off allowance, so that a coordinate computed to land on an edge node is inside.
  const double tol = 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi)});
  GridPosition<S> p;
  p.value = coordinate;
  if (value < lo - tol || value > hi + tol) {
    if (table.extrapolation == Extrapolation::Error) {
      throw Error(fmt::format(
          "airfoil table '{}': {} {} is outside the grid [{}, {}] (extrapolation: error; "
          "extrapolation: clamp would hold the edge values)",
          table.name, quantity, value, lo, hi));
    }
    clamped = true;
  }
  if (value < lo || value > hi) p.value = std::clamp(value, lo, hi);
  if (grid.size() == 1) return p;
  const auto upper = std::upper_bound(grid.begin(), grid.end(), ccflutter::value(p.value));
  p.i =
      std::min<std::size_t>(std::max<std::ptrdiff_t>(upper - grid.begin() - 1, 0), grid.size() - 2);
  p.t = (p.value - grid[p.i]) / (grid[p.i + 1] - grid[p.i]);
  return p;
}

// ---- monotone cubic (PCHIP, Fritsch-Carlson) -----------------------------------------------

/// Up to 4 grid nodes around the cell [i, i+1]: i-1..i+2 where they exist; `k` is the local
/// index of node i. With the neighbours present the node slopes equal those of a global PCHIP.
struct Stencil {
  std::size_t first = 0, count = 1, k = 0;
};

Stencil make_stencil(std::size_t n, std::size_t i) {
  if (n == 1) return {};
  Stencil s;
  s.first = i > 0 ? i - 1 : 0;
  const std::size_t last = std::min(n - 1, i + 2);
  s.count = last - s.first + 1;
  s.k = i - s.first;
  return s;
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

/// Interior node slope: weighted harmonic mean of the secants, 0 at a local extremum.
template <class Y>
Y interior_slope(double h_left, Y d_left, double h_right, Y d_right) {
  if (sign(value(d_left)) * sign(value(d_right)) <= 0) return 0.0;
  const double w1 = 2.0 * h_right + h_left, w2 = h_right + 2.0 * h_left;
  return (w1 + w2) / (w1 / d_left + w2 / d_right);
}

/// End node slope: three-point formula limited to keep the end interval monotone.
/// (h0, d0) is the end interval, (h1, d1) its neighbour.
template <class Y>
Y end_slope(double h0, Y d0, double h1, Y d1) {
  Y d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (sign(value(d)) != sign(value(d0))) {
    d = 0.0;
  } else if (sign(value(d0)) != sign(value(d1)) && std::abs(value(d)) > 3.0 * std::abs(value(d0))) {
    d = 3.0 * d0;
  }
  return d;
}

/// PCHIP value at x in the stencil's cell [xs[k], xs[k+1]] (m = 1..4 nodes); the node values
/// ys and x may carry derivatives (Dual), the result then does.
template <class Y, class S>
auto pchip(const double* xs, const Y* ys, std::size_t m, std::size_t k, S x) {
  using R = decltype(Y() * S());
  if (m == 1) return R(ys[0]);
  std::array<double, 3> h{};
  std::array<Y, 3> d{};
  for (std::size_t j = 0; j + 1 < m; ++j) {
    h[j] = xs[j + 1] - xs[j];
    d[j] = (ys[j + 1] - ys[j]) / h[j];
  }
  if (m == 2) return R(ys[0] + d[0] * (x - xs[0]));
  Y s0, s1;  // slopes at the cell's nodes k and k+1
  if (k > 0) {
    s0 = interior_slope(h[k - 1], d[k - 1], h[k], d[k]);
  } else {
    s0 = end_slope(h[0], d[0], h[1], d[1]);
  }
  if (k + 2 < m) {
    s1 = interior_slope(h[k], d[k], h[k + 1], d[k + 1]);
  } else {
    s1 = end_slope(h[k], d[k], h[k - 1], d[k - 1]);
  }
  const double hk = h[k];
  const S t = (x - xs[k]) / hk;
  const S t2 = t * t, t3 = t2 * t;
  return R((2.0 * t3 - 3.0 * t2 + 1.0) * ys[k] + (t3 - 2.0 * t2 + t) * hk * s0 +
           (-2.0 * t3 + 3.0 * t2) * ys[k + 1] + (t3 - t2) * hk * s1);
}

// ---- interpolation on one alpha slice ------------------------------------------------------

template <class S>
struct SlicePoint {
  GridPosition<S> mach, cmu;
};

double cell(const AirfoilTable& t, const std::vector<double>& column, std::size_t ia,
            std::size_t im, std::size_t ic) {
  return column[(ia * t.mach.size() + im) * t.cmu.size() + ic];
}

template <class S>
S bilinear(const AirfoilTable& t, const std::vector<double>& column, std::size_t ia,
           const SlicePoint<S>& p) {
  const std::size_t im1 = std::min(p.mach.i + 1, t.mach.size() - 1);
  const std::size_t ic1 = std::min(p.cmu.i + 1, t.cmu.size() - 1);
  const S tm = p.mach.t, tc = p.cmu.t;
  // In differences of the corner values f_mc: f = f00 + tc dc + tm (dm + tc dmc). A Dual's
  // derivative is then tc' (dc + tm dmc) + tm' (dm + tc dmc), each difference of neighbouring
  // data exact or nearly so; the weighted form (1 - tc) f00 + tc f01 would carry the derivative
  // as a difference of two products of size |f|, losing eps |f| / |f01 - f00| (1e-10 relative
  // on flat CC data, where a slope changes by 2e-5 across a cell).
  const double f00 = cell(t, column, ia, p.mach.i, p.cmu.i), f01 = cell(t, column, ia, p.mach.i, ic1);
  const double f10 = cell(t, column, ia, im1, p.cmu.i), f11 = cell(t, column, ia, im1, ic1);
  const double dc = f01 - f00, dm = f10 - f00, dmc = (f11 - f10) - dc;
  return f00 + tc * dc + tm * (dm + tc * dmc);
}

/// Tensor-product PCHIP: along C_mu on each Mach node of the stencil, then along Mach.
template <class S>
S monotone(const AirfoilTable& t, const std::vector<double>& column, std::size_t ia,
           const SlicePoint<S>& p) {
  const Stencil sm = make_stencil(t.mach.size(), p.mach.i);
  const Stencil sc = make_stencil(t.cmu.size(), p.cmu.i);
  std::array<S, 4> along_mach{};
  std::array<double, 4> row{};
  for (std::size_t r = 0; r < sm.count; ++r) {
    for (std::size_t j = 0; j < sc.count; ++j) {
      row[j] = cell(t, column, ia, sm.first + r, sc.first + j);
    }
    along_mach[r] = pchip(&t.cmu[sc.first], row.data(), sc.count, sc.k, p.cmu.value);
  }
  return pchip(&t.mach[sm.first], along_mach.data(), sm.count, sm.k, p.mach.value);
}

template <class S>
S interpolate(const AirfoilTable& t, const std::vector<double>& column, std::size_t ia,
              const SlicePoint<S>& p) {
  return t.interpolation == Interpolation::Monotone ? monotone(t, column, ia, p)
                                                    : bilinear(t, column, ia, p);
}

}  // namespace

std::vector<std::string> AirfoilTable::problems() const {
  std::vector<std::string> out;
  check_grid(alpha, "alpha", out);
  check_grid(mach, "mach", out);
  check_grid(cmu, "cmu", out);
  check_column(*this, lift_slope, "lift_slope", out);
  check_column(*this, moment_slope, "moment_slope", out);
  return out;
}

namespace {

template <class S>
AirfoilPointT<S> lookup_at(const AirfoilTable& table, S mach, S cmu, double alpha_deg) {
  // Cheap shape checks only; problems() is the full validation, run once when a table is read.
  const std::size_t cells = cell_count(table);
  if (cells == 0 || table.lift_slope.size() != cells || table.moment_slope.size() != cells) {
    throw Error(
        fmt::format("airfoil table '{}' is not usable: {}", table.name, joined_problems(table)));
  }
  AirfoilPointT<S> out{0.0, 0.0, false};
  GridPosition<double> a;
  if (table.alpha.size() == 1) {
    if (!(std::abs(alpha_deg - table.alpha[0]) <= 1e-9)) {
      throw Error(fmt::format(
          "airfoil table '{}' holds data at alpha = {} deg only, asked for alpha = {} deg",
          table.name, table.alpha[0], alpha_deg));
    }
  } else {
    a = locate(table.alpha, alpha_deg, "alpha [deg]", table, out.clamped);
  }
  SlicePoint<S> p;
  p.mach = locate(table.mach, mach, "Mach", table, out.clamped);
  p.cmu = locate(table.cmu, cmu, "C_mu", table, out.clamped);

  // Linear in alpha between the two slices around alpha_deg (one slice for a single alpha).
  const std::size_t a1 = std::min(a.i + 1, table.alpha.size() - 1);
  for (const auto& [column, result] : {std::pair{&table.lift_slope, &out.lift_slope},
                                       std::pair{&table.moment_slope, &out.moment_slope}}) {
    const S low = interpolate(table, *column, a.i, p);
    const S high = a.t > 0.0 ? interpolate(table, *column, a1, p) : low;
    *result = (1.0 - a.t) * low + a.t * high;
  }
  return out;
}

}  // namespace

AirfoilPoint lookup(const AirfoilTable& table, double mach, double cmu, double alpha_deg) {
  return lookup_at(table, mach, cmu, alpha_deg);
}

AirfoilPointT<Dual> lookup(const AirfoilTable& table, Dual mach, Dual cmu, double alpha_deg) {
  return lookup_at(table, mach, cmu, alpha_deg);
}

AirfoilPoint Airfoil::at(double mach, double cmu, double alpha_deg) const {
  if (table) return lookup(*table, mach, cmu, alpha_deg);
  return AirfoilPoint{lift_slope, moment_slope, false};
}

AirfoilPointT<Dual> Airfoil::at(Dual mach, Dual cmu, double alpha_deg) const {
  if (table) return lookup(*table, mach, cmu, alpha_deg);
  return AirfoilPointT<Dual>{lift_slope, moment_slope, false};
}

double aero_center(const AirfoilPoint& p) {
  if (p.lift_slope == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return 0.25 - p.moment_slope / p.lift_slope;  // moment_slope = lift_slope (1/4 - x_ac)
}

// ---- compact bytes (the parsed-table cache) -------------------------------------------------

namespace {

// Bump when AirfoilTable or the encoding changes: older cache files are then ignored.
constexpr std::uint32_t kTableFormat = 1;
constexpr std::string_view kTableMagic = "ccflutter-airfoil-table\n";

void put_u64(std::string& out, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out += static_cast<char>((v >> (8 * k)) & 0xff);
}
void put_text(std::string& out, const std::string& s) {
  put_u64(out, s.size());
  out += s;
}
void put_doubles(std::string& out, const std::vector<double>& v) {
  put_u64(out, v.size());
  for (const double x : v) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    put_u64(out, bits);
  }
}

/// Reads what put_* wrote; any inconsistency makes ok() false and every later read empty.
class TableReader {
 public:
  explicit TableReader(std::string_view b) : b_(b) {}
  bool ok() const { return ok_; }
  bool done() const { return ok_ && at_ == b_.size(); }
  std::uint64_t u64() {
    if (!take(8)) return 0;
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[at_ - 8 + k])) << (8 * k);
    return v;
  }
  std::string text() {
    const std::uint64_t n = u64();
    if (!ok_ || n > b_.size() - at_ || !take(static_cast<std::size_t>(n))) return {};
    return std::string(b_.substr(at_ - n, n));
  }
  std::vector<double> doubles() {
    const std::uint64_t n = u64();
    if (!ok_ || n > (b_.size() - at_) / 8) {  // no allocation beyond what the bytes hold
      ok_ = false;
      return {};
    }
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& x : v) {
      const std::uint64_t bits = u64();
      std::memcpy(&x, &bits, sizeof x);
    }
    return v;
  }

 private:
  bool take(std::size_t n) {
    if (!ok_ || n > b_.size() - at_) return ok_ = false;
    at_ += n;
    return true;
  }
  std::string_view b_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace

std::string encode_table(const AirfoilTable& t) {
  std::string out(kTableMagic);
  put_u64(out, kTableFormat);
  put_text(out, t.name);
  put_text(out, t.description);
  put_text(out, t.source);
  put_u64(out, t.interpolation == Interpolation::Monotone ? 1 : 0);
  put_u64(out, t.extrapolation == Extrapolation::Clamp ? 1 : 0);
  for (const auto* v : {&t.alpha, &t.mach, &t.cmu, &t.lift_slope, &t.moment_slope}) put_doubles(out, *v);
  return out;
}

std::optional<AirfoilTable> decode_table(std::string_view bytes) {
  if (bytes.substr(0, kTableMagic.size()) != kTableMagic) return std::nullopt;
  TableReader r(bytes.substr(kTableMagic.size()));
  if (r.u64() != kTableFormat) return std::nullopt;
  AirfoilTable t;
  t.name = r.text();
  t.description = r.text();
  t.source = r.text();
  const std::uint64_t interpolation = r.u64(), extrapolation = r.u64();
  if (interpolation > 1 || extrapolation > 1) return std::nullopt;
  t.interpolation = interpolation == 1 ? Interpolation::Monotone : Interpolation::Bilinear;
  t.extrapolation = extrapolation == 1 ? Extrapolation::Clamp : Extrapolation::Error;
  for (auto* v : {&t.alpha, &t.mach, &t.cmu, &t.lift_slope, &t.moment_slope}) *v = r.doubles();
  if (!r.done()) return std::nullopt;
  return t;
}

}  // namespace ccflutter::aero
