// Catch2 fixtures and checks shared by the repair tests: the shipped EG2018 inputs (skipped with
// a warning when absent), and what a repaired network must satisfy along its intersection lines
// (issue 14), measured from the written curves alone (line_agreement.hpp).
#ifndef LOFT_TESTS_REPAIR_REPAIR_CHECKS_HPP
#define LOFT_TESTS_REPAIR_REPAIR_CHECKS_HPP

#include <catch2/catch.hpp>

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "grid_fixture.hpp"
#include "line_agreement.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair/curve_network_repair.hpp"
#include "loft/repair/native_triangulation.hpp"

namespace loft_test {

// The shipped EG2018 input `name` ("Bermano" or "newliver"), read; when it is absent (the data
// are not part of loft) a warning and no value: the caller returns, the test is skipped visibly.
inline std::optional<loft::CurveNetwork<double>> shipped_network(const std::string& name) {
  const std::string file = shipped_contour(name);
  if (file.empty()) {
    WARN("shipped data absent (" << name << ".contour under " << LOFT_SHARED_DIR
                                 << "/data/anchor-xsec/EG2018), skipped");
    return std::nullopt;
  }
  return loft::read_contour<double>(file);
}

// The sizes of a shipped input's repair: the formats note's (`published_params`), or loft-repair's
// defaults (step and area relative to the input's size, the default lambda).
enum class ShippedSizes { Published, Relative };

// A shipped input, the parameters of its repair and the repair by the native triangulator, kept
// together (the later steps of a repair take the input and the parameters again).
struct ShippedRepair {
  ShippedRepair(loft::CurveNetwork<double> input, const loft::RepairParams<double>& p,
                loft::NativeTriangulator triangulator)
      : net(std::move(input)), params(p), repair(triangulator) {}
  loft::CurveNetwork<double> net;
  loft::RepairParams<double> params;
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
};

// The shipped input `name` repaired at `sizes` by `triangulator`; when the input is absent a
// warning and nullptr (the caller returns, the test is skipped visibly).
inline std::unique_ptr<ShippedRepair> repaired_shipped(
    const std::string& name, ShippedSizes sizes,
    loft::NativeTriangulator triangulator = loft::NativeTriangulator()) {
  auto input = shipped_network(name);
  if (!input) return nullptr;
  const auto p = sizes == ShippedSizes::Published
                     ? published_params(name)
                     : loft::with_relative_sizes(loft::RepairParams<double>{}, *input);
  auto r = std::make_unique<ShippedRepair>(std::move(*input), p, triangulator);
  r->repair.compute(r->net, r->params);
  return r;
}

// Both measurements of `check_agrees_on_lines`, for further checks and reports.
struct LineAgreement {
  LineDisagreement labels;
  LineCrossings crossings;
};

// The network `out` agrees exactly along its lines: the two planes' labels differ nowhere on
// more than `min_labelled` of labelled line length, curves do cross the lines, and every
// crossing is one point with bit-identical coordinates in both planes' vertex lists (no curve
// edge crosses a line between its ends).
template <class Network>
LineAgreement check_agrees_on_lines(const Network& out, double min_labelled = 0) {
  LineAgreement a{line_disagreement(out), line_crossings(out)};
  CHECK(a.labels.labelled > min_labelled);
  CHECK(a.labels.differ == 0);
  CHECK(a.crossings.on_line > 0);
  CHECK(a.crossings.unmatched == 0);
  CHECK(a.crossings.edge_crossings == 0);
  return a;
}

// A finished `CurveNetworkRepair`: consistent (no inconsistent shared vertex left), and its
// result agrees exactly along its lines (`check_agrees_on_lines`).
template <class Repair>
LineAgreement check_repaired(const Repair& repair, double min_labelled = 0) {
  CHECK(repair.stats().inconsistent_after == 0);
  return check_agrees_on_lines(repair.result(), min_labelled);
}

}  // namespace loft_test

#endif
