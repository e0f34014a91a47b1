// Deterministic mode back end: the 0–1 program after the log transform, solved by Cbc (COIN-OR branch
// and cut) over Clp. Why Cbc rather than an own branch and bound: it is a maintained Debian package
// with strong cuts, presolve and heuristics; the cover rows are knapsack constraints for which its
// cut generators are made. The exactness of the final answer is checked outside (solve.cpp).
#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>

#include <cmath>
#include <mutex>

#include "coin_rows.hpp"
#include "solvers.hpp"

namespace twtlkit::alloc::detail {

namespace {
// CbcMain0/CbcMain1 read their arguments through process-wide state (the command reader of
// CbcSolver.cpp), so two solves at once in one process corrupt each other's options — seen from
// the Python module's threads as "String of -quit is illegal …" and "no assignment within the time
// limit". One Cbc driver run at a time per process, like Ipopt (ipopt.cpp); the time limit counts
// from when the run starts.
std::mutex& cbc_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

MilpOutcome cbc_solve(const AllocationProblem& problem, const std::vector<double>& b, double time_limit) {
  MilpOutcome out;
  const std::size_t n = problem.num_robots(), k_count = problem.num_tasks(), cols = k_count + 1;
  const int num_cols = static_cast<int>(n * cols);
  CoinPackedMatrix matrix(false, 0, 0);  // row-ordered
  matrix.setDimensions(0, num_cols);
  std::vector<double> row_lo, row_hi;
  append_simplex_rows(matrix, row_lo, row_hi, n, cols);  // (3c)
  for (std::size_t k = 0; k < k_count; ++k) {
    if (!(b[k] > 0)) continue;  // vacuous task
    std::vector<int> idx;
    std::vector<double> val;
    for (std::size_t i = 0; i < n; ++i) {
      const double l = problem.l(i, k);
      if (l <= 0) continue;
      // w = −log(1 − L); capped at b + 1 (one robot with w ≥ b meets the task alone), so L = 1 is finite.
      const double w = l >= 1.0 ? b[k] + 1.0 : std::min(-std::log1p(-l), b[k] + 1.0);
      idx.push_back(static_cast<int>(i * cols + k));
      val.push_back(w);
    }
    matrix.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
    row_lo.push_back(b[k]);
    row_hi.push_back(COIN_DBL_MAX);
  }
  std::vector<double> col_lo(static_cast<std::size_t>(num_cols), 0.0), col_hi(static_cast<std::size_t>(num_cols), 1.0);
  std::vector<double> obj(static_cast<std::size_t>(num_cols));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < cols; ++k) obj[i * cols + k] = -problem.v(i, k);  // Cbc minimizes

  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.loadProblem(matrix, col_lo.data(), col_hi.data(), obj.data(), row_lo.data(), row_hi.data());
  for (int j = 0; j < num_cols; ++j) solver.setInteger(j);
  CbcModel model(solver);
  // The standard Cbc driver (CbcMain1) with its default cut generators (knapsack covers, Gomory,
  // probing, …) and heuristics; a bare CbcModel::branchAndBound has none and branches far more.
  CbcSolverUsefulData data;
  const std::lock_guard<std::mutex> lock(cbc_mutex());
  CbcMain0(model, data);
  const std::string seconds = std::to_string(std::max(0.01, time_limit));
  const char* argv[] = {"twtlkit", "-log", "0", "-slog", "0", "-sec", seconds.c_str(), "-ratioGap", "0",
                        "-allowableGap", "1e-9", "-solve", "-quit"};
  model.messageHandler()->setLogLevel(0);
  CbcMain1(static_cast<int>(sizeof argv / sizeof argv[0]), argv, model, [](CbcModel*, int) { return 0; }, data);
  out.nodes = static_cast<std::uint64_t>(model.getNodeCount());
  if (model.isProvenInfeasible()) {
    out.status = MilpOutcome::Status::Infeasible;
    return out;
  }
  if (model.bestSolution() == nullptr) {
    out.status = model.isProvenOptimal() ? MilpOutcome::Status::Infeasible : MilpOutcome::Status::Limit;
    return out;
  }
  const double* sol = model.bestSolution();
  out.x.assign(sol, sol + num_cols);
  for (double& v : out.x) v = v > 0.5 ? 1.0 : 0.0;
  out.objective = -model.getObjValue();
  out.bound = -model.getBestPossibleObjValue();
  out.status = model.isProvenOptimal() ? MilpOutcome::Status::Optimal : MilpOutcome::Status::Limit;
  return out;
}

}  // namespace twtlkit::alloc::detail
