// The readers' delivery modes: the arrival queue's bound and wake-up, and samples reaching a
// Reader through each mode over real DDS on loopback.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds/delivery.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "idl/v2xPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using eco_msgs::v2x::PerceptionFrame;
using eco_msgs::v2x::PerceptionFramePubSubType;

TEST(ArrivalQueue, KeepsTheNewestSamplesUpToItsCapacity) {
  eco::dds::ArrivalQueue<int> queue;
  queue.set_capacity(3);
  queue.push({1, 2});
  queue.push({3, 4, 5});
  EXPECT_EQ(queue.take(), (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(queue.take().empty());
}

TEST(ArrivalQueue, WaitReturnsWhenASampleArrivesAndTimesOutWithout) {
  eco::dds::ArrivalQueue<int> queue;
  EXPECT_FALSE(queue.wait(20ms));
  std::thread producer([&] {
    std::this_thread::sleep_for(50ms);
    queue.push({7});
  });
  EXPECT_TRUE(queue.wait(10s));
  producer.join();
  EXPECT_EQ(queue.take(), (std::vector<int>{7}));
}

TEST(ArrivalQueue, AWaitThatPollsFirstSeesSamplesDuringAndAfterThePoll) {
  eco::dds::ArrivalQueue<int> queue;
  queue.push({1});
  EXPECT_TRUE(queue.wait(1ms, 1s));  // queued before: found by the first look
  EXPECT_EQ(queue.take(), (std::vector<int>{1}));
  // A poll longer than the timeout ends with the timeout.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(queue.wait(20ms, 10s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  for (const auto arrives_after : {5ms, 100ms}) {  // within the 30 ms poll, then after it
    std::thread producer([&] {
      std::this_thread::sleep_for(arrives_after);
      queue.push({2});
    });
    EXPECT_TRUE(queue.wait(10s, 30ms)) << "a sample after " << arrives_after.count() << " ms";
    producer.join();
    EXPECT_EQ(queue.take(), (std::vector<int>{2}));
  }
  EXPECT_FALSE(queue.wait(0ms, 0ms));  // taken: nothing left
}

// Domain 232, above every other test's range (tests/CMakeLists.txt); the cases of this file,
// each its own process, take turns on it through a lock file held until the process exits.
int claim_domain() {
  constexpr int kDomain = 232;
  const auto lock = std::filesystem::temp_directory_path() / "eco_dds_delivery_test_domain.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + lock.string());
  return kDomain;
}

eco::dds::ParticipantOptions options(int domain, const std::string& name) {
  return {std::filesystem::path(ECO_SOURCE_DIR) / "configs/dds/loopback.xml", domain, name};
}

PerceptionFrame frame(std::uint64_t tick) {
  PerceptionFrame f;
  f.simulation_id("delivery-test");
  f.episode_id("e");
  f.tick(tick);
  return f;
}

template <typename Ready>
bool poll_until(Ready ready, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(DdsDelivery, EveryModeGetsEverySampleInOrder) {
  const int domain = claim_domain();
  eco::dds::Participant simulator(options(domain, "delivery-writer"));
  eco::dds::Participant policy(options(domain, "delivery-reader"));
  eco::dds::Writer<PerceptionFrame, PerceptionFramePubSubType> writer(
      simulator, eco::dds::topics::kPerception);
  eco::dds::Reader<PerceptionFrame, PerceptionFramePubSubType> on_take(
      policy, eco::dds::topics::kPerception);
  eco::dds::Reader<PerceptionFrame, PerceptionFramePubSubType> on_arrival(
      policy, eco::dds::topics::kPerception, eco::dds::Delivery::on_arrival);
  std::mutex mutex;
  std::vector<std::uint64_t> handled;
  eco::dds::Reader<PerceptionFrame, PerceptionFramePubSubType> handler(
      policy, eco::dds::topics::kPerception, [&](const PerceptionFrame& f) {
        std::lock_guard lock(mutex);
        handled.push_back(f.tick());
      });
  ASSERT_TRUE(poll_until([&] { return writer.matched() == 3; }, 10s)) << "readers not matched";
  ASSERT_TRUE(poll_until(
      [&] { return on_take.matched() && on_arrival.matched() && handler.matched(); }, 10s));

  // Two ticks, one at a time, as the lockstep sends them (the history keeps two per instance).
  std::vector<std::uint64_t> taken, arrived;
  for (std::uint64_t tick : {1u, 2u}) {
    ASSERT_TRUE(writer.write(frame(tick)));
    ASSERT_TRUE(on_arrival.wait(5s)) << "tick " << tick << " did not arrive";
    for (const auto& f : on_arrival.take()) arrived.push_back(f.tick());
    ASSERT_TRUE(on_take.wait(5s));
    for (const auto& f : on_take.take()) taken.push_back(f.tick());
  }
  EXPECT_EQ(arrived, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(taken, (std::vector<std::uint64_t>{1, 2}));
  ASSERT_TRUE(poll_until(
      [&] {
        std::lock_guard lock(mutex);
        return handled.size() == 2;
      },
      5s));
  EXPECT_EQ(handled, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_TRUE(handler.take().empty()) << "a handler's samples are not queued as well";
}

}  // namespace
