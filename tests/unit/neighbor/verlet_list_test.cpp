// The Verlet list must find every overlapping pair that the all-pairs search finds.

#include "granpile/neighbor/verlet_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "granpile/contact/pair_forces.hpp"

namespace granpile {
namespace {

// Polydisperse disks in a box, some fixed, some exactly on cell borders.
ParticleStore randomDisks(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> pos(0.0, 0.02);
  std::uniform_real_distribution<double> rad(0.3e-3, 0.9e-3);
  ParticleStore p;
  for (int i = 0; i < n; ++i) {
    Vec2 x{pos(rng), pos(rng)};
    if (i % 17 == 0) x.x = 0.0;   // on the box edge
    if (i % 23 == 0) x.z = 0.02;  // on the other edge
    p.add(x, rad(rng), 1e-5, i % 5 == 0, 0);
  }
  return p;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapsFromList(const VerletList& list,
                                                                      const ParticleStore& p) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  forEachOverlap(list.pairs(), p, [&](IndexPair pair, Vec2, double, std::size_t) {
    out.emplace_back(pair.i, pair.j);
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapsBruteForce(const ParticleStore& p) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const IndexPair pair : allPairsInContact(p)) out.emplace_back(pair.i, pair.j);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(VerletList, SameContactsAsAllPairsOnRandomConfigurations) {
  std::mt19937 rng(12345);
  std::size_t contacts = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const ParticleStore p = randomDisks(rng, 400);
    VerletList list(0.1e-3);
    list.build(p);
    const auto expected = overlapsBruteForce(p);
    EXPECT_EQ(overlapsFromList(list, p), expected) << "trial " << trial;
    contacts += expected.size();
  }
  EXPECT_GT(contacts, 20u * 10u);  // the trials compared contacts, not empty lists
}

TEST(VerletList, StaysCorrectAfterMovesSmallerAndLargerThanTheSkin) {
  std::mt19937 rng(777);
  const double skin = 0.2e-3;
  ParticleStore p = randomDisks(rng, 400);
  VerletList list(skin);
  list.build(p);
  // Moves below skin/2 keep the list; larger ones must trigger a rebuild.
  for (double step : {0.2 * skin, 0.45 * skin, 0.8 * skin, 3.0 * skin}) {
    std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.isFixed(i)) continue;
      const double a = angle(rng);
      p.position[i] += step * Vec2{std::cos(a), std::sin(a)};
    }
    const long before = list.builds();
    list.update(p);
    EXPECT_EQ(overlapsFromList(list, p), overlapsBruteForce(p)) << "move " << step / skin;
    if (step > 0.5 * skin) {
      EXPECT_GT(list.builds(), before) << "no rebuild after a large move";
    }
  }
}

TEST(VerletList, KeepsTheListWhileNobodyMovedHalfTheSkin) {
  std::mt19937 rng(9);
  ParticleStore p = randomDisks(rng, 100);
  VerletList list(1e-4);
  list.build(p);
  p.position[3].x += 0.49e-4;
  EXPECT_FALSE(list.needsRebuild(p));
  p.position[3].x += 0.02e-4;
  EXPECT_TRUE(list.needsRebuild(p));
}

TEST(VerletList, LeavesOutPairsOfTwoFixedParticles) {
  ParticleStore p;
  p.add({0, 0}, 1e-3, 1.0, true, 0);
  p.add({1.5e-3, 0}, 1e-3, 1.0, true, 0);
  p.add({0.75e-3, 1.5e-3}, 1e-3, 1.0, false, 1);
  VerletList list(1e-4);
  list.build(p);
  for (const IndexPair pair : list.pairs()) EXPECT_FALSE(p.isFixed(pair.i) && p.isFixed(pair.j));
  EXPECT_EQ(list.pairs().size(), 2u);
}

TEST(VerletList, ARebuildKeepsTheSpringsOfThePairsItKeeps) {
  // Four disks in a row; each listed pair's spring set to a number of its own. Moving disk 3
  // away drops pair (2, 3); moving disk 0 next to disk 2 adds pair (0, 2). The rebuilt list
  // finds the springs of the pairs it kept, and starts the new one at 0.
  ParticleStore p;
  for (int k = 0; k < 4; ++k) p.add({1e-3 * k, 0.0}, 0.5e-3, 1e-6, false, 1);
  VerletList list(0.2e-3, true);
  list.build(p);
  ASSERT_EQ(list.pairs().size(), 3u);
  const auto tag = [](IndexPair q) { return 10.0 * q.i + q.j; };
  for (std::size_t k = 0; k < list.pairs().size(); ++k) {
    list.springs()[k] = {tag(list.pairs()[k]), -tag(list.pairs()[k])};
  }
  p.position[3] = {10e-3, 0.0};
  p.position[0] = {1.5e-3, 0.9e-3};
  list.build(p);
  bool added = false;
  for (std::size_t k = 0; k < list.pairs().size(); ++k) {
    const IndexPair q = list.pairs()[k];
    EXPECT_NE(q, (IndexPair{2, 3}));
    const bool kept = q == IndexPair{0, 1} || q == IndexPair{1, 2};
    EXPECT_EQ(list.springs()[k].tangential, kept ? tag(q) : 0.0) << q.i << " " << q.j;
    EXPECT_EQ(list.springs()[k].rolling, kept ? -tag(q) : 0.0);
    added = added || q == IndexPair{0, 2};
  }
  EXPECT_TRUE(added);
  ASSERT_EQ(list.springs().size(), list.pairs().size());
}

TEST(PairBlocks, EveryPairLiesInItsBlockOrTheNextOne) {
  // The threaded scatter runs even blocks at once, then odd ones: it is race-free only if a
  // pair of block b touches no particle beyond block b+1.
  std::mt19937 rng(4242);
  long checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    ParticleStore p = randomDisks(rng, 3000);
    // Number the particles along z, as the pile builder does, so partners are close in index.
    std::vector<std::size_t> order(p.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return p.position[a].z < p.position[b].z; });
    ParticleStore sorted;
    for (std::size_t i : order) {
      sorted.add(p.position[i], p.radius[i], p.mass[i], p.isFixed(i), 0);
    }
    VerletList list(0.1e-3);
    list.build(sorted);
    const PairBlocks& blocks = list.blocks();
    ASSERT_GE(blocks.count(), 1u);
    EXPECT_EQ(blocks.start.back(), list.pairs().size());
    for (std::size_t b = 0; b < blocks.count(); ++b) {
      for (std::uint32_t k = blocks.start[b]; k < blocks.start[b + 1]; ++k) {
        const IndexPair pair = list.pairs()[k];
        EXPECT_GE(pair.i, b * blocks.length);
        EXPECT_LT(pair.i, (b + 1) * blocks.length);
        EXPECT_LT(pair.j, (b + 2) * blocks.length);
        ++checked;
      }
    }
    EXPECT_GE(blocks.count(), 2u) << "one block tests nothing of the scatter";
  }
  EXPECT_GT(checked, 10000);
}

}  // namespace
}  // namespace granpile
