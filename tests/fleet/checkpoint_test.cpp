// A robot's checkpoint (fleet/checkpoint.hpp): the text round trip is exact, a robot resumed from
// a checkpoint continues EXACTLY as the same robot without the interruption (the oracle: the
// uninterrupted robot, same assignments — learned state and random stream both restored), and a
// truncated, altered or foreign file is refused with a message saying why.
#include "twtlkit/fleet/checkpoint.hpp"

#include <gtest/gtest.h>

#include "fleet_test_util.hpp"
#include "twtlkit/fleet/loop.hpp"
#include "twtlkit/fleet/robot_node.hpp"

namespace twtlkit::fleet {
namespace {

using testing::small_setup;

constexpr const char* kSha = "5ca1ab1e";

RobotNode node(std::uint32_t i) {
  const SimulationSetup& s = small_setup();
  return RobotNode(i, s.robot_names[i], s.models[i], s.starts[i]);
}

RunParameters run() {
  SimulationOptions so;
  so.seed = 11;
  so.iteration = 2;
  return run_parameters(small_setup(), so);
}

/// A fixed, mixed assignment for episode e (some mass on each task and the virtual task).
AssignmentMessage assignment(const RobotNode& n, std::uint64_t e) {
  const double a = 0.2 + 0.1 * static_cast<double>(e % 5);
  return AssignmentMessage{
      e, n.id(), n.index(), Assignment{{a, 0.5 - a / 2, 0.5 - a / 2}}, BoundKind::Adaptive, false};
}

void run_episodes(RobotNode& n, std::uint64_t from, std::uint64_t to,
                  std::vector<OutcomeMessage>* out = nullptr) {
  for (std::uint64_t e = from; e < to; ++e) {
    OutcomeMessage o = n.execute(assignment(n, e));
    if (out) out->push_back(std::move(o));
  }
}

TEST(RobotCheckpoint, TextRoundTripIsExact) {
  RobotNode n = node(1);
  n.begin_run(run());
  run_episodes(n, 0, 60);
  const RobotCheckpoint c = n.checkpoint("run-7", 60, kSha);
  std::uint64_t total = 0;
  for (const auto& row : c.learned.n)
    for (std::uint64_t x : row) total += x;
  EXPECT_GT(total, 0u);  // it learned something worth keeping
  const std::string text = encode_checkpoint(c);
  const CheckpointRead back = decode_checkpoint(text, "g1", kSha);
  ASSERT_TRUE(back.checkpoint) << back.error;
  EXPECT_EQ(*back.checkpoint, c);  // every double bit for bit, the stream state, the counts
  EXPECT_EQ(encode_checkpoint(*back.checkpoint), text);
}

TEST(RobotCheckpoint, ResumedRobotContinuesExactlyAsUninterrupted) {
  // Horizon edge cases too: resume after 0 and 1 episodes, and after many.
  for (std::uint64_t cut : {0u, 1u, 2u, 45u}) {
    RobotNode straight = node(0), first = node(0), second = node(0);
    straight.begin_run(run());
    std::vector<OutcomeMessage> expected, got;
    run_episodes(straight, 0, 80, &expected);
    first.begin_run(run());
    run_episodes(first, 0, cut, &got);
    const CheckpointRead read =
        decode_checkpoint(encode_checkpoint(first.checkpoint("r", cut, kSha)), "d1", kSha);
    ASSERT_TRUE(read.checkpoint) << read.error;
    second.resume_run(run(), *read.checkpoint);
    EXPECT_EQ(second.stats(cut).stats.tasks.size(), 2u);
    run_episodes(second, cut, 80, &got);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t e = 0; e < got.size(); ++e) {
      EXPECT_EQ(got[e].outcome.role, expected[e].outcome.role)
          << "cut " << cut << ", episode " << e;
      EXPECT_EQ(got[e].outcome.reward, expected[e].outcome.reward)
          << "cut " << cut << ", episode " << e;
      EXPECT_EQ(got[e].outcome.end_state, expected[e].outcome.end_state)
          << "cut " << cut << ", episode " << e;
    }
    EXPECT_EQ(second.checkpoint("r", 80, kSha), straight.checkpoint("r", 80, kSha))
        << "cut " << cut;
  }
}

TEST(RobotCheckpoint, CorruptedOrTruncatedFileIsRefused) {
  RobotNode n = node(2);
  n.begin_run(run());
  run_episodes(n, 0, 30);
  const std::string text = encode_checkpoint(n.checkpoint("run", 30, kSha));
  // One digit changed in the middle (a count or a value): the checksum no longer matches.
  std::string altered = text;
  const std::size_t at = altered.find("\nn 0 ");
  ASSERT_NE(at, std::string::npos);
  const std::size_t digit = altered.find_first_of("0123456789", at + 10);
  altered[digit] = altered[digit] == '7' ? '8' : '7';
  CheckpointRead r = decode_checkpoint(altered, "g2", kSha);
  EXPECT_FALSE(r.checkpoint);
  EXPECT_NE(r.error.find("checksum mismatch"), std::string::npos) << r.error;
  // Cut short anywhere: refused.
  for (std::size_t len : {std::size_t{0}, std::size_t{10}, text.size() / 2, text.size() - 3}) {
    r = decode_checkpoint(text.substr(0, len), "g2", kSha);
    EXPECT_FALSE(r.checkpoint) << len;
    EXPECT_FALSE(r.error.empty()) << len;
  }
  // A well-sealed text whose numbers do not fit the robot (shape) is refused by the robot.
  RobotCheckpoint wrong = n.checkpoint("run", 30, kSha);
  wrong.learned.q.pop_back();
  const CheckpointRead sealed = decode_checkpoint(encode_checkpoint(wrong), "g2", kSha);
  ASSERT_TRUE(sealed.checkpoint);
  RobotNode fresh = node(2);
  EXPECT_THROW(fresh.resume_run(run(), *sealed.checkpoint), std::invalid_argument);
  wrong = n.checkpoint("run", 30, kSha);
  wrong.learned.n_success[0][0] = wrong.learned.n[0][0] + 1;  // more successes than episodes
  EXPECT_THROW(fresh.resume_run(run(), wrong), std::invalid_argument);
}

TEST(RobotCheckpoint, ForeignFileIsRefused) {
  RobotNode n = node(1);
  n.begin_run(run());
  run_episodes(n, 0, 5);
  const std::string text = encode_checkpoint(n.checkpoint("run", 5, kSha));
  CheckpointRead r = decode_checkpoint(text, "g2", kSha);  // another robot's
  EXPECT_FALSE(r.checkpoint);
  EXPECT_NE(r.error.find("foreign checkpoint: it is robot 'g1's, not 'g2's"), std::string::npos)
      << r.error;
  r = decode_checkpoint(text, "g1", "deadbeef");  // another scenario's
  EXPECT_FALSE(r.checkpoint);
  EXPECT_NE(r.error.find("written for the scenario with SHA-256 5ca1ab1e"), std::string::npos)
      << r.error;
  r = decode_checkpoint("hello\nsha256 00\n", "g1", kSha);
  EXPECT_FALSE(r.checkpoint);
  EXPECT_NE(r.error.find("not a twtlkit robot checkpoint"), std::string::npos) << r.error;
  RobotNode other = node(2);
  EXPECT_THROW(other.resume_run(run(), *decode_checkpoint(text, "g1", kSha).checkpoint),
               std::invalid_argument);
}

}  // namespace
}  // namespace twtlkit::fleet
