// Cost functions made in blocks for one Ceres problem, and the cost function type that can live there. A year's
// problem has about 300,000 residuals; made one by one, each cost function was three allocations (the cost function,
// its functor, Ceres' count of its uses in an ordered map) and three frees, a third of building and destroying each
// pass's problem (docs/performance.md, "The problem's cost functions in blocks").
#pragma once

#include <ceres/ceres.h>

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace reckon::graph_internal {

/// A cost function that holds its functor by value and differentiates it as ceres::AutoDiffCostFunction does: the
/// same ceres::internal calls (ceres/autodiff_cost_function.h), so the residuals and Jacobians are the same bits.
template <typename Functor, int kResiduals, int... kBlockSizes>
class InlineAutoDiffCost final : public ceres::SizedCostFunction<kResiduals, kBlockSizes...> {
 public:
  static_assert(kResiduals != ceres::DYNAMIC, "a residual count fixed at compile time");
  explicit InlineAutoDiffCost(const Functor& functor) : functor_(functor) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    using Dims = typename ceres::SizedCostFunction<kResiduals, kBlockSizes...>::ParameterDims;
    if (jacobians == nullptr) return ceres::internal::VariadicEvaluate<Dims>(functor_, parameters, residuals);
    return ceres::internal::AutoDifferentiate<kResiduals, Dims>(functor_, parameters, kResiduals, residuals,
                                                                jacobians);
  }

 private:
  Functor functor_;
};

/// Owns the cost functions (and the robust loss) of one Ceres problem. The problem must be made with
/// ProblemOptions() (Ceres then neither counts nor deletes them) and destroyed before the arena.
class CostArena {
 public:
  CostArena() = default;
  ~CostArena();
  CostArena(const CostArena&) = delete;
  CostArena& operator=(const CostArena&) = delete;

  /// A new Cost(args...) in the arena's current block, alive until the arena is destroyed.
  template <typename Cost, typename... Args>
  Cost* Make(Args&&... args) {
    static_assert(alignof(Cost) <= kBlockAlign, "the blocks' alignment");
    made_.push_back(nullptr);  // Grown first: a throw here leaves nothing constructed untracked.
    Cost* cost = new (Allocate(sizeof(Cost), alignof(Cost))) Cost(std::forward<Args>(args)...);
    made_.back() = cost;
    return cost;
  }
  /// Keeps `loss` (may be null) and returns it.
  ceres::LossFunction* Keep(std::unique_ptr<ceres::LossFunction> loss);
  /// Room for `n` more cost functions in the arena's list, so that it does not grow by doubling.
  void Reserve(std::size_t n) { made_.reserve(made_.size() + n); }

  /// Options for a problem whose cost and loss functions an arena owns.
  static ceres::Problem::Options ProblemOptions();

 private:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 20;
  static constexpr std::size_t kBlockAlign = 64;
  struct BlockFree {
    void operator()(std::byte* p) const { ::operator delete(p, std::align_val_t{kBlockAlign}); }
  };
  /// `bytes` at a multiple of `align` (which divides kBlockAlign) from a block's start.
  void* Allocate(std::size_t bytes, std::size_t align);

  std::vector<std::unique_ptr<std::byte, BlockFree>> blocks_;
  std::size_t used_ = kBlockBytes;  // Bytes taken in blocks_.back(); full before the first block.
  std::vector<ceres::CostFunction*> made_;
  std::vector<std::unique_ptr<ceres::LossFunction>> losses_;
};

}  // namespace reckon::graph_internal
