// Linear models from the table and summary numbers for the closing report.
#pragma once
#include <Eigen/Dense>
#include <string>

#include "avfed/stabder/trim.hpp"

namespace avfed::stabder {

// Open-loop coupled 8-state model [u w q theta v p r phi] from one table point: derivatives plus
// the linearized rigid-body kinematics about the trim (memo eqs. 19-22 linearized, flat Earth).
Eigen::Matrix<double, 8, 8> OpenLoopMatrix(const TandemParameters& p, const TablePoint& tp, bool coupled);

// Human-readable summary: residuals, step halving, fit residuals, eigenvalues, B1 and C gates.
std::string Summarize(const TandemModel& m, const Table& t);

}  // namespace avfed::stabder
