#include "csdp_problem.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <new>
#include <vector>

extern "C" {
#include <csdp/declarations.h>
}

namespace hysim::sdp_detail {
namespace {

// CSDP frees everything it is given with free() (free_prob), so all of it comes from malloc.
template <class T>
T* c_array(std::size_t count) {
  void* p = std::calloc(count, sizeof(T));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}

// Where a reduced block lives in CSDP's block-diagonal matrix: matrix blocks keep their own
// CSDP block, 1x1 blocks share one diagonal (LP) block.
struct Placement {
  int csdp_block = 0;  // 1-based
  int offset = 0;      // position inside a diagonal block (0 for matrix blocks)
};

struct Layout {
  std::vector<Placement> placement;
  std::vector<int> sizes;  // per CSDP block, 0-based index = block - 1
  int diagonal_block = 0;  // 1-based, 0 if none
  int total_size = 0;
};

Layout make_layout(const ReducedProblem& problem) {
  Layout layout;
  int scalars = 0;
  for (const auto& b : problem.blocks)
    if (b.constant.rows() == 1) ++scalars;
  for (const auto& b : problem.blocks) {
    if (b.constant.rows() > 1) {
      layout.sizes.push_back(static_cast<int>(b.constant.rows()));
      layout.placement.push_back({static_cast<int>(layout.sizes.size()), 0});
    } else {
      layout.placement.push_back({-1, 0});
    }
  }
  if (scalars > 0) {
    layout.sizes.push_back(scalars);
    layout.diagonal_block = static_cast<int>(layout.sizes.size());
    int next = 0;
    for (std::size_t i = 0; i < problem.blocks.size(); ++i)
      if (layout.placement[i].csdp_block < 0) layout.placement[i] = {layout.diagonal_block, next++};
  }
  for (int s : layout.sizes) layout.total_size += s;
  return layout;
}

}  // namespace

std::string validate_for_csdp(const ReducedProblem& problem) {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  if (problem.variable_count() == 0) note("no decision variables");
  if (problem.blocks.empty()) note("no PSD block");
  std::vector<bool> used(problem.variable_count(), false);
  for (const auto& b : problem.blocks) {
    if (b.constant.rows() < 1 || b.constant.rows() != b.constant.cols()) note(fmt::format("block '{}' is not square", b.name));
    if (!b.constant.allFinite()) note(fmt::format("block '{}' has a non-finite constant", b.name));
    if ((b.constant - b.constant.transpose()).cwiseAbs().maxCoeff() > 0.0)
      note(fmt::format("block '{}' has an unsymmetric constant", b.name));
    for (const auto& [k, F] : b.coefficients) {
      if (k < 0 || k >= problem.variable_count()) note(fmt::format("block '{}' refers to variable {}", b.name, k));
      else used[k] = true;
      if (F.rows() != b.constant.rows() || F.cols() != b.constant.cols()) note(fmt::format("block '{}': coefficient shape", b.name));
      else if (!F.allFinite() || (F - F.transpose()).cwiseAbs().maxCoeff() > 0.0)
        note(fmt::format("block '{}': coefficient of variable {} is unsymmetric or not finite", b.name, k));
    }
  }
  for (int k = 0; k < problem.variable_count(); ++k)
    if (!used[k]) note(fmt::format("variable {} appears in no block (CSDP would abort on the empty constraint)", k));
  if (!problem.objective.allFinite()) note("non-finite objective");
  return problems;
}

CsdpOutcome run_csdp(const ReducedProblem& problem) {
  const Layout layout = make_layout(problem);
  const int k = problem.variable_count();
  const int nblocks = static_cast<int>(layout.sizes.size());

  // C = -F0, block by block (CSDP's dual constraint is sum_k y_k A_k - C >= 0).
  blockmatrix C;
  C.nblocks = nblocks;
  C.blocks = c_array<blockrec>(nblocks + 1);
  for (int b = 1; b <= nblocks; ++b) {
    const int size = layout.sizes[b - 1];
    C.blocks[b].blocksize = size;
    if (b == layout.diagonal_block) {
      C.blocks[b].blockcategory = DIAG;
      C.blocks[b].data.vec = c_array<double>(size + 1);
    } else {
      C.blocks[b].blockcategory = MATRIX;
      C.blocks[b].data.mat = c_array<double>(static_cast<std::size_t>(size) * size);
    }
  }
  for (std::size_t i = 0; i < problem.blocks.size(); ++i) {
    const auto& block = problem.blocks[i];
    const Placement& where = layout.placement[i];
    if (where.csdp_block == layout.diagonal_block) {
      C.blocks[where.csdp_block].data.vec[where.offset + 1] = -block.constant(0, 0);
    } else {
      const int size = static_cast<int>(block.constant.rows());
      for (int col = 1; col <= size; ++col)
        for (int row = 1; row <= size; ++row)
          C.blocks[where.csdp_block].data.mat[ijtok(row, col, size)] = -block.constant(row - 1, col - 1);
    }
  }

  double* a = c_array<double>(k + 1);
  for (int j = 0; j < k; ++j) a[j + 1] = problem.objective[j];

  // A_k: one sparse block per (variable, CSDP block) with its upper-triangle nonzeros.
  constraintmatrix* constraints = c_array<constraintmatrix>(k + 1);
  for (int j = 1; j <= k; ++j) constraints[j].blocks = nullptr;
  for (int b = nblocks; b >= 1; --b) {  // prepend, so each list ends up in increasing block order
    for (int j = 0; j < k; ++j) {
      struct Entry {
        int i, jj;
        double v;
      };
      std::vector<Entry> entries;
      for (std::size_t i = 0; i < problem.blocks.size(); ++i) {
        if (layout.placement[i].csdp_block != b) continue;
        for (const auto& [var, F] : problem.blocks[i].coefficients) {
          if (var != j) continue;
          if (b == layout.diagonal_block) {
            entries.push_back({layout.placement[i].offset + 1, layout.placement[i].offset + 1, F(0, 0)});
          } else {
            for (int col = 0; col < F.cols(); ++col)
              for (int row = 0; row <= col; ++row)
                if (F(row, col) != 0.0) entries.push_back({row + 1, col + 1, F(row, col)});
          }
        }
      }
      if (entries.empty()) continue;
      auto* sb = c_array<sparseblock>(1);
      sb->blocknum = b;
      sb->blocksize = layout.sizes[b - 1];
      sb->constraintnum = j + 1;
      sb->numentries = static_cast<int>(entries.size());
      sb->entries = c_array<double>(entries.size() + 1);
      sb->iindices = c_array<int>(entries.size() + 1);
      sb->jindices = c_array<int>(entries.size() + 1);
      for (std::size_t e = 0; e < entries.size(); ++e) {
        sb->iindices[e + 1] = entries[e].i;
        sb->jindices[e + 1] = entries[e].jj;
        sb->entries[e + 1] = entries[e].v;
      }
      sb->issparse = 1;
      sb->nextbyblock = nullptr;
      sb->next = constraints[j + 1].blocks;
      constraints[j + 1].blocks = sb;
    }
  }

  blockmatrix X, Z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  initsoln(layout.total_size, k, C, a, constraints, &X, &y, &Z);
  CsdpOutcome outcome;
  outcome.blocks = nblocks;
  outcome.return_code = easy_sdp(layout.total_size, k, C, a, constraints, problem.objective_constant, &X, &y, &Z, &pobj, &dobj);
  outcome.w = Vector(k);
  for (int j = 0; j < k; ++j) outcome.w[j] = y[j + 1];
  // CSDP's primal is a maximisation of tr(C X) = -(our minimisation's dual bound); report both in
  // the sense of the LMI problem (minimise), where dobj = objective at y.
  outcome.primal_objective = pobj;
  outcome.dual_objective = dobj;
  free_prob(layout.total_size, k, C, a, constraints, X, y, Z);
  return outcome;
}

}  // namespace hysim::sdp_detail
