#include "cellmatrix/morphometry/contacts.hpp"

#include <gtest/gtest.h>

#include "cellmatrix/morphometry/test_images.hpp"

namespace cellmatrix::morphometry {
namespace {

using testing::make_state;
using testing::paint_cell;

std::function<bool(double, double)> square(int x0, int y0, int size) {
  return [=](double x, double y) { return x >= x0 && x < x0 + size && y >= y0 && y < y0 + size; };
}

// Two 3 × 3 squares side by side share 3 axial and 4 diagonal site pairs.
TEST(Contacts, SideBySideSquaresShareSevenMooreSitePairs) {
  CpmState state = make_state(20, 20);
  const CellId a = state.add_cell(1), b = state.add_cell(1), c = state.add_cell(1);
  paint_cell(state, a, square(2, 2, 3));
  paint_cell(state, b, square(5, 2, 3));
  paint_cell(state, c, square(15, 15, 3));
  const std::vector<ContactPair> pairs = contact_pairs(state.lattice());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], (ContactPair{a, b, 7}));
  EXPECT_EQ(contact_counts(pairs, state.cells().cell_count()), (std::vector<int>{0, 1, 1, 0}));
}

TEST(Contacts, CornerTouchCountsAGapDoesNot) {
  CpmState state = make_state(20, 20);
  const CellId a = state.add_cell(1), b = state.add_cell(1), c = state.add_cell(1);
  paint_cell(state, a, square(2, 2, 3));
  paint_cell(state, b, square(5, 5, 3));  // touches a at one corner only
  paint_cell(state, c, square(9, 5, 3));  // one medium column away from b
  const std::vector<ContactPair> pairs = contact_pairs(state.lattice());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], (ContactPair{a, b, 1}));
}

TEST(Contacts, PeriodicBoundaryJoinsOppositeEdges) {
  for (Boundary boundary : {Boundary::kPeriodic, Boundary::kWall}) {
    CpmState state = make_state(12, 12, boundary, boundary);
    const CellId a = state.add_cell(1), b = state.add_cell(1);
    paint_cell(state, a, square(0, 4, 2));
    paint_cell(state, b, square(10, 4, 2));
    EXPECT_EQ(contact_pairs(state.lattice()).size(), boundary == Boundary::kPeriodic ? 1u : 0u);
  }
}

// Cell a spans x = 2 … 5; cell b (4 wide) starts at x = 8, moves one site per MCS, touches a
// (from x = 6) in MCS 2 … 6 and moves away again.
std::vector<ContactFrame> approach_and_leave(std::int64_t interval) {
  const int positions[] = {8, 7, 6, 6, 6, 6, 6, 7, 8, 9};
  std::vector<ContactFrame> frames;
  for (int frame = 0; frame < 10; ++frame) {
    CpmState state = make_state(30, 10);
    const CellId a = state.add_cell(1), b = state.add_cell(1);
    paint_cell(state, a, square(2, 3, 4));
    paint_cell(state, b, square(positions[frame], 3, 4));
    frames.push_back({frame * interval, contact_pairs(state.lattice())});
  }
  return frames;
}

TEST(ContactEvents, FiveFramesInContactLastFiveMcs) {
  const std::vector<ContactEvent> events = contact_events(approach_and_leave(1));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].first, 1u);
  EXPECT_EQ(events[0].second, 2u);
  EXPECT_EQ(events[0].first_mcs, 2);
  EXPECT_EQ(events[0].last_mcs, 6);
  EXPECT_EQ(events[0].duration_mcs, 5);
  EXPECT_FALSE(events[0].open_at_start);
  EXPECT_FALSE(events[0].open_at_end);
  // Sampled every 10 MCS, the same frames stand for 50 MCS.
  EXPECT_EQ(contact_events(approach_and_leave(10))[0].duration_mcs, 50);
}

TEST(ContactEvents, RepeatedAndUnfinishedContacts) {
  const ContactPair ab{1, 2, 3}, ac{1, 3, 1};
  const std::vector<ContactFrame> frames{
      {0, {ab}}, {1, {ab, ac}}, {2, {}}, {3, {ab}}, {4, {ab, ac}}};
  const std::vector<ContactEvent> events = contact_events(frames);
  ASSERT_EQ(events.size(), 4u);          // a–b twice, a–c twice
  EXPECT_TRUE(events[0].open_at_start);  // a–b at 0 … 1
  EXPECT_EQ(events[0].duration_mcs, 2);
  EXPECT_EQ(events[1].first_mcs, 3);  // a–b at 3 … 4, still in contact at the end
  EXPECT_TRUE(events[1].open_at_end);
  EXPECT_EQ(events[2].duration_mcs, 1);  // a–c at 1
  EXPECT_EQ(events[3].first_mcs, 4);
  const std::vector<ContactFrame> uneven{{0, {}}, {1, {}}, {3, {}}};
  EXPECT_THROW(contact_events(uneven), std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix::morphometry
