// The c10d process group behind DataParallel (the one translation unit that sees Gloo).
#include "voxscene/model/data_parallel.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <torch/torch.h>

#include "model/data_parallel_tensors.h"
#include "voxscene/error.h"

namespace voxscene {

namespace {

// An exception's message without torch's C++ backtrace.
std::string messageOf(const std::exception& e) {
  if (const auto* c = dynamic_cast<const c10::Error*>(&e)) return c->what_without_backtrace();
  return e.what();
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

struct DataParallel::Impl {
  DataParallelOptions opt;
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;

  // Runs one collective; a failure (a rank gone, a timeout) becomes an Error naming it.
  template <class Fn>
  void run(const std::string& what, Fn&& fn) const {
    try {
      fn()->wait();
    } catch (const std::exception& e) {
      throw Error("data parallel: rank " + std::to_string(opt.rank) + " of " + std::to_string(opt.world_size) +
                  " lost the other ranks during " + what + " (" + messageOf(e) +
                  "); stopping: resume every rank from the last checkpoint with --resume");
    }
  }
};

namespace {

bool isLoopback(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

}  // namespace

DataParallel::DataParallel(const DataParallelOptions& opt) : world_size_(opt.world_size), rank_(opt.rank) {
  if (opt.world_size < 1) throw ConfigError("world_size must be at least 1, got " + std::to_string(opt.world_size));
  if (opt.rank < 0 || opt.rank >= opt.world_size)
    throw ConfigError("rank " + std::to_string(opt.rank) + " is outside a world of " +
                      std::to_string(opt.world_size));
  if (opt.world_size == 1) return;
  if (opt.master_port < 1 || opt.master_port > 65535)
    throw ConfigError("master_port must be in 1..65535, got " + std::to_string(opt.master_port));
  if (!(opt.timeout_s > 0)) throw ConfigError("timeout_s must be positive");
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(opt.timeout_s * 1000));
  auto impl = std::make_unique<Impl>();
  impl->opt = opt;
  const std::string where = "rank " + std::to_string(opt.rank) + " of " + std::to_string(opt.world_size) + " at " +
                            opt.master_addr + ":" + std::to_string(opt.master_port);
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(opt.master_port);
    so.isServer = opt.rank == 0;
    so.numWorkers = static_cast<std::size_t>(opt.world_size);
    so.timeout = timeout;
    impl->store = c10::make_intrusive<c10d::TCPStore>(opt.master_addr, so);
    auto go = c10d::ProcessGroupGloo::Options::create(timeout);
    // The interface: GLOO_SOCKET_IFNAME as torch reads it; loopback for a local group;
    // else the one this host's name resolves to.
    if (const char* ifname = std::getenv("GLOO_SOCKET_IFNAME"); ifname && *ifname)
      go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(ifname));
    else if (isLoopback(opt.master_addr))
      go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    else
      go->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    impl->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl->store, opt.rank, opt.world_size, go);
  } catch (const std::exception& e) {
    throw Error("data parallel: " + where + ": the group did not form within " + seconds(opt.timeout_s) +
                " s (" + messageOf(e) + ")");
  }
  impl_ = std::move(impl);
}

DataParallel::~DataParallel() = default;

int DataParallel::rank() const { return rank_; }
int DataParallel::worldSize() const { return world_size_; }

bool DataParallel::anyRank(bool flag, const std::string& what) const {
  if (!impl_) return flag;
  std::vector<torch::Tensor> t{torch::full({1}, flag ? 1.f : 0.f)};
  detail::allReduceSum(this, t, what);
  return t[0].item<float>() > 0.f;
}

namespace detail {

void allReduceSum(const DataParallel* dp, std::vector<torch::Tensor>& t, const std::string& what) {
  if (!dp || !dp->impl() || t.empty()) return;
  // Gloo reduces host tensors; a CUDA tensor goes through a host copy.
  std::vector<torch::Tensor> host;
  for (const auto& x : t) host.push_back(x.device().is_cpu() ? x.contiguous() : x.to(torch::kCPU).contiguous());
  for (auto& h : host) {
    std::vector<torch::Tensor> one{h};
    dp->impl()->run(what, [&] { return dp->impl()->group->allreduce(one); });
  }
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!t[i].is_same(host[i])) t[i].copy_(host[i]);
}

torch::Tensor meanOverRanks(const DataParallel* dp, const torch::Tensor& t, const std::string& what) {
  if (!dp || !dp->impl()) return t;
  std::vector<torch::Tensor> one{t / static_cast<double>(dp->worldSize())};
  allReduceSum(dp, one, what);
  return one[0];
}

void averageGradients(const DataParallel* dp, const std::vector<torch::Tensor>& params) {
  if (!dp || !dp->impl()) return;
  torch::NoGradGuard ng;
  std::vector<torch::Tensor> grads;
  for (const auto& p : params) {
    if (!p.requires_grad()) continue;
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    grads.push_back(p.grad());
  }
  if (grads.empty()) return;
  std::vector<torch::Tensor> flat{torch::cat([&] {
    std::vector<torch::Tensor> v;
    for (const auto& g : grads) v.push_back(g.reshape({-1}));
    return v;
  }())};
  allReduceSum(dp, flat, "the gradient all-reduce");
  flat[0].div_(static_cast<double>(dp->worldSize()));
  std::int64_t at = 0;
  for (auto& g : grads) {
    const std::int64_t n = g.numel();
    g.copy_(flat[0].slice(0, at, at + n).view_as(g));
    at += n;
  }
}

torch::Tensor allGatherRows(const DataParallel* dp, const torch::Tensor& rows, const std::string& what) {
  if (!dp || !dp->impl()) return rows;
  torch::NoGradGuard ng;
  std::vector<torch::Tensor> in{rows.detach().to(torch::kCPU).contiguous()};
  std::vector<std::vector<torch::Tensor>> out(1);
  for (int r = 0; r < dp->worldSize(); ++r) out[0].push_back(torch::empty_like(in[0]));
  dp->impl()->run(what, [&] { return dp->impl()->group->allgather(out, in); });
  return torch::cat(out[0], 0).to(rows.device());
}

}  // namespace detail

}  // namespace voxscene
