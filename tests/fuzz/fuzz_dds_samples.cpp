// Every handler of a sample off the network: SPaT, signal-controller state, perception frames,
// command batches (policy and simulator), policy weights, rollout tasks and chunks (trainer and
// workers). The first byte picks the type, the rest is its CDR payload: NaN, huge sequences,
// unknown ids, out-of-order ticks. Each sample is accepted or refused with a reason; nothing may
// crash, hang or throw anything but a refusal.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string_view>

#include "dds_sample_types.hpp"
#include "learn/policy_file.hpp"
#include "training/wire.hpp"
#include "v2x/convert.hpp"

namespace {

using eco::fuzz::SampleKind;

[[noreturn]] void finding(const std::string& what) {
  std::cerr << what << "\n";
  std::abort();
}

void refused(const eco::v2x::Rejection& why) {
  if (why && why->empty()) finding("a refusal without a reason");
}

// A handler that refuses by throwing: any exception but `Refusal` escapes, as it would in the
// service, and a refusal must give its reason.
template <typename Refusal = std::exception, typename Handler>
void handled(Handler&& handler) {
  try {
    handler();
  } catch (const Refusal& e) {
    if (std::string_view(e.what()).empty()) finding("a refusal without a reason");
  }
}

void handle(SampleKind kind, const std::uint8_t* data, std::size_t size) {
  using namespace eco_msgs;
  namespace fz = eco::fuzz;
  switch (kind) {
    case SampleKind::kSpat: {
      v2x::Spat m;
      eco::spat::SpatFrame frame;
      if (fz::deserialize<v2x::SpatPubSubType>(data, size, m))
        refused(eco::v2x::from_message(m, frame));
      break;
    }
    case SampleKind::kSignalController: {
      sim::SignalController m;
      eco::spat::ControllerState state;
      if (!fz::deserialize<sim::SignalControllerPubSubType>(data, size, m)) break;
      const auto why = eco::v2x::from_message(m, state);
      refused(why);
      // An accepted controller state must be one SPaT can be computed from.
      if (!why) (void)eco::spat::encode_spat(state, m.tick(), m.time_s());
      break;
    }
    case SampleKind::kPerceptionFrame: {
      v2x::PerceptionFrame m;
      if (!fz::deserialize<v2x::PerceptionFramePubSubType>(data, size, m)) break;
      for (const auto& p : m.perceptions()) {
        eco::sumo::LocalPerception local;
        const auto why = eco::v2x::from_message(p, local);
        refused(why);
        if (!why && (!std::isfinite(local.perception.speed_m_s) || local.vehicle_id.empty()))
          finding("an unfit perception was accepted");
      }
      break;
    }
    case SampleKind::kCommandBatch: {
      control::CommandBatch m;
      if (!fz::deserialize<control::CommandBatchPubSubType>(data, size, m)) break;
      for (const auto& c : m.commands()) {
        const auto why = eco::v2x::check_command(c, m.tick(), 2.6, 4.5);
        refused(why);
        if (!why && !c.defer() && !(c.accel_m_s2() >= -4.5 - 1e-6 && c.accel_m_s2() <= 2.6 + 1e-6))
          finding("a command outside the limits was accepted");
      }
      break;
    }
    case SampleKind::kPolicyWeights: {
      training::PolicyWeights m;
      if (!fz::deserialize<training::PolicyWeightsPubSubType>(data, size, m)) break;
      const auto& bytes = m.policy_file();
      handled([&] {
        eco::learn::decode_policy(
            std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), "weights");
      });
      break;
    }
    case SampleKind::kRolloutTask: {
      training::RolloutTask m;
      if (!fz::deserialize<training::RolloutTaskPubSubType>(data, size, m)) break;
      handled([&] { eco::training::task_from_message(m); });
      break;
    }
    case SampleKind::kRolloutChunk: {
      training::RolloutChunk m;
      if (!fz::deserialize<training::RolloutChunkPubSubType>(data, size, m)) break;
      eco::training::ChunkAssembler assembler(m.run_id());
      handled<eco::training::WireError>([&] { assembler.add(m, m.version()); });
      break;
    }
    case SampleKind::kCount:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto kind =
      static_cast<SampleKind>(data[0] % static_cast<std::uint8_t>(SampleKind::kCount));
  handle(kind, data + 1, size - 1);
  return 0;
}
