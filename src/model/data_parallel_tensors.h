// The collectives on tensors behind DataParallel, for the models' torch code. Every
// function is local (a no-op or a copy) for a null group or one rank.
#pragma once

#include <string>
#include <vector>

#include <torch/torch.h>

#include "voxscene/model/data_parallel.h"

namespace voxscene::detail {

// Sums `t` over the ranks, in place.
void allReduceSum(const DataParallel* dp, std::vector<torch::Tensor>& t, const std::string& what);
// The mean of `t` (a host tensor, e.g. a batch's loss) over the ranks.
torch::Tensor meanOverRanks(const DataParallel* dp, const torch::Tensor& t, const std::string& what);
// The mean over the ranks of each parameter's gradient (an undefined gradient counts as
// zeros), in place: one flat buffer, one all-reduce.
void averageGradients(const DataParallel* dp, const std::vector<torch::Tensor>& params);
// Every rank's `rows` (the same shape on each), concatenated along dim 0 in rank order:
// what one process holding the whole batch would have.
torch::Tensor allGatherRows(const DataParallel* dp, const torch::Tensor& rows, const std::string& what);

}  // namespace voxscene::detail
