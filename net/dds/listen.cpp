#include "net/dds/listen.hpp"

#include <array>
#include <chrono>

#include "net/dds/json.hpp"
#include "net/dds/participant.hpp"

namespace keel::net::dds {
namespace {

template <typename Msg>
uint64_t take_all(dds_entity_t reader, const std::function<void(const std::string&)>& on_sample,
                  uint64_t budget) {
  constexpr int32_t kBatch = 32;
  std::array<Msg, kBatch> samples{};
  std::array<void*, kBatch> ptrs{};
  for (size_t i = 0; i < ptrs.size(); ++i) ptrs[i] = &samples[i];
  std::array<dds_sample_info_t, kBatch> infos{};
  uint64_t n_out = 0;
  while (budget == 0 || n_out < budget) {
    const dds_return_t n = dds_take(reader, ptrs.data(), infos.data(), kBatch, kBatch);
    if (n <= 0) break;
    for (int32_t i = 0; i < n && (budget == 0 || n_out < budget); ++i) {
      const auto k = static_cast<size_t>(i);
      constexpr auto kReplace = nlohmann::ordered_json::error_handler_t::replace;
      // A disposal (dds_dispose: no data; dds_writedispose: "valid" data with the fields
      // zeroed) is printed as a disposal with its key, never as a sample at ECEF 0,0,0.
      // A bare unregistration without data (the writer let go) is not printed.
      const bool disposed = infos[k].instance_state == DDS_IST_NOT_ALIVE_DISPOSED;
      if (disposed) {
        on_sample(disposal_json(samples[k], true).dump(-1, ' ', false, kReplace));
        ++n_out;
        continue;
      }
      if (!infos[k].valid_data) continue;
      on_sample(to_json(samples[k]).dump(-1, ' ', false, kReplace));
      ++n_out;
    }
  }
  return n_out;
}

}  // namespace

ListenResult listen(const ListenOptions& opt,
                    const std::function<void(const std::string&)>& on_sample,
                    const volatile bool* stop) {
  ListenResult res;
  auto pp = Participant::create(opt.domain_id, res.error);
  if (!pp) return res;
  // Keep up to 256 samples per instance so a slow terminal loses nothing it was sent.
  const dds_entity_t reader = pp->reader(opt.topic, res.error, 256);
  if (reader == 0) return res;
  const dds_entity_t ws = dds_create_waitset(pp->handle());
  const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  if (ws < 0 || rc < 0 || dds_waitset_attach(ws, rc, reader) != DDS_RETCODE_OK) {
    res.error = "dds: cannot set up a waitset for " + std::string(info(opt.topic).dds_name);
    return res;
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (opt.count == 0 || res.received < opt.count) {
    if (stop != nullptr && *stop) break;
    dds_duration_t wait = DDS_MSECS(100);
    if (opt.timeout_s > 0) {
      const double left = opt.timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (left <= 0) {
        res.timed_out = true;
        break;
      }
      if (left < 0.1) wait = static_cast<dds_duration_t>(left * 1e9);
    }
    (void)dds_waitset_wait(ws, nullptr, 0, wait);
    const uint64_t budget = opt.count == 0 ? 0 : opt.count - res.received;
    switch (opt.topic) {
      case Topic::kVehicleState: res.received += take_all<VehicleStateMsg>(reader, on_sample, budget); break;
      case Topic::kMasterState: res.received += take_all<MasterStateMsg>(reader, on_sample, budget); break;
      case Topic::kRemoteEntities: res.received += take_all<RemoteEntityMsg>(reader, on_sample, budget); break;
      case Topic::kControlInput: res.received += take_all<ControlInputMsg>(reader, on_sample, budget); break;
      case Topic::kHealth: res.received += take_all<KernelHealthMsg>(reader, on_sample, budget); break;
      case Topic::kSonarWaterfall: res.received += take_all<SonarWaterfallMsg>(reader, on_sample, budget); break;
    }
  }
  return res;
}

}  // namespace keel::net::dds
