// Data-parallel training over torch.distributed (c10d): N processes ("ranks") each
// train on their share of every batch; after each backward pass the gradients are
// averaged across the ranks (and the VQ-VAE's codebook statistics summed), so every rank
// takes the same optimiser step and holds the same weights. N ranks of batch B are one
// process of batch N·B (tests/test_data_parallel.cpp checks this).
//
// The group is Gloo over TCP (ProcessGroupGloo with a TCPStore at master_addr:port,
// which rank 0 serves); both ship in Debian's CPU libtorch. On a CUDA build the tensors
// go through Gloo from host memory (NCCL is not wired). Every collective has a timeout:
// a rank that dies or stops answering makes the others throw Error naming the step's
// operation, never hang.
//
// torch stays behind this interface (src/model/data_parallel.cpp; the models reach
// the tensors through src/model/data_parallel_tensors.h).
// Thread-safety: one thread at a time per instance, and every rank must make the same
// calls in the same order (the collectives pair up by order).
#pragma once

#include <memory>
#include <string>

namespace voxscene {

struct DataParallelOptions {
  int world_size = 1;                     // 1: one process, no group, every call local
  int rank = 0;                           // 0 .. world_size - 1; rank 0 serves the store
  std::string master_addr = "127.0.0.1";  // host of rank 0
  int master_port = 29500;
  double timeout_s = 300;                 // joining and each collective
};

class DataParallel {
 public:
  // Joins the group (blocks until all ranks are there, at most timeout_s). Throws
  // ConfigError for a rank outside the world, Error when the group cannot be formed.
  explicit DataParallel(const DataParallelOptions& opt = {});
  ~DataParallel();
  DataParallel(const DataParallel&) = delete;
  DataParallel& operator=(const DataParallel&) = delete;

  int rank() const;
  int worldSize() const;
  bool isMain() const { return rank() == 0; }  // the rank that writes checkpoints and logs
  // True on every rank when `flag` is true on any (a stop request reaches them all).
  bool anyRank(bool flag, const std::string& what) const;

  struct Impl;
  Impl* impl() const { return impl_.get(); }  // nullptr for one process

 private:
  int world_size_ = 1, rank_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxscene
