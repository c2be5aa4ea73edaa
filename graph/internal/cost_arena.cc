// Cost functions made in blocks for one Ceres problem (graph/internal/cost_arena.h).
#include "graph/internal/cost_arena.h"

#include <stdexcept>

namespace reckon::graph_internal {

CostArena::~CostArena() {
  for (ceres::CostFunction* cost : made_) {
    if (cost) cost->~CostFunction();
  }
}

ceres::LossFunction* CostArena::Keep(std::unique_ptr<ceres::LossFunction> loss) {
  ceres::LossFunction* kept = loss.get();
  if (kept) losses_.push_back(std::move(loss));
  return kept;
}

ceres::Problem::Options CostArena::ProblemOptions() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

void* CostArena::Allocate(std::size_t bytes, std::size_t align) {
  if (bytes > kBlockBytes) throw std::length_error("CostArena: a cost function larger than a block");
  // A block starts kBlockAlign-aligned, which `align` divides (Make's static_assert).
  std::size_t at = (used_ + align - 1) / align * align;
  if (at + bytes > kBlockBytes) {
    std::unique_ptr<std::byte, BlockFree> block(
        static_cast<std::byte*>(::operator new(kBlockBytes, std::align_val_t{kBlockAlign})));
    blocks_.push_back(std::move(block));
    at = 0;
  }
  used_ = at + bytes;
  return blocks_.back().get() + at;
}

}  // namespace reckon::graph_internal
