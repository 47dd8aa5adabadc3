// Checkpoint files: each method's state read back as written, and every damaged file refused
// with a message that says what is wrong.

#include "granpile/io/checkpoint.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

fs::path scratch(const std::string& name) {
  return fs::path(testing::TempDir()) / ("checkpoint_test_" + name);
}

RelaxState common(long step) {
  RelaxState s;
  s.step = step;
  s.neighbors = {
      {{0, 1}, {1, 2}}, {{2.5e-7, -0.125}, {0.0, 0.0}}, {{0.5, 1.0}, {1.5, 2.0}, {2.5, 3.0}}, 7};
  return s;
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string refusal(const fs::path& path) {
  try {
    readCheckpoint(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read without complaint)";
}

TEST(Checkpoint, EachMethodsStateReadsBackAsWritten) {
  MdState md;
  for (int k = 0; k < 6; ++k) md.gear[k] = {{0.1 * k, -0.2 * k}, {1e-300, 3.0}};
  md.keRisingChecks = 3;
  md.previousKineticEnergy = 1.25e-9;
  md.previousTotalEnergy = 3.5e-6;
  md.progress = {{0.125, 4200}, {2.75e-6, 4100}};
  md.damping = {12.5, 400, {{1, 2}, {3, 4}}, {{5, 6}, {7, 8}}, {}, {}};
  FireState fire{{{1, 2}},
                 {{-3, 4}},
                 {0.5},
                 {-0.25},
                 {{1e-9, -2e-9}},
                 {3e-7},
                 {1e-6, 0.2, 15, 2},
                 {{0.0625, 900}, {-1.5, 800}}};
  NewtonState newton{{{9, 8}, {7, 6}}};
  long checked = 0;
  for (const RelaxState& state :
       {RelaxState{common(11).step, common(11).neighbors, md},
        RelaxState{12, common(12).neighbors, fire}, RelaxState{13, common(13).neighbors, newton}}) {
    const fs::path file = scratch("roundtrip.gpck");
    writeCheckpoint(file, Checkpoint{"pile.toml", "[pile]\nL = 9\n", {"relax.dt=1e-6"}, state});
    const Checkpoint back = readCheckpoint(file);
    EXPECT_EQ(back.scenarioSource, "pile.toml");
    EXPECT_EQ(back.scenarioText, "[pile]\nL = 9\n");
    EXPECT_EQ(back.overrides, std::vector<std::string>{"relax.dt=1e-6"});
    EXPECT_EQ(back.state.step, state.step);
    EXPECT_EQ(back.state.neighbors.pairs, state.neighbors.pairs);
    ASSERT_EQ(back.state.neighbors.springs.size(), 2u);
    EXPECT_EQ(back.state.neighbors.springs[0].tangential, 2.5e-7);
    EXPECT_EQ(back.state.neighbors.springs[0].rolling, -0.125);
    EXPECT_EQ(back.state.neighbors.builtAt, state.neighbors.builtAt);
    EXPECT_EQ(back.state.neighbors.builds, 7);
    ASSERT_EQ(back.state.method.index(), state.method.index());
    if (const auto* m = std::get_if<MdState>(&back.state.method)) {
      EXPECT_EQ(m->gear, md.gear);
      EXPECT_EQ(m->keRisingChecks, 3);
      EXPECT_EQ(m->previousKineticEnergy, 1.25e-9);
      EXPECT_EQ(m->previousTotalEnergy, 3.5e-6);
      EXPECT_EQ(m->progress.residual.least, 0.125);
      EXPECT_EQ(m->progress.residual.at, 4200);
      EXPECT_EQ(m->progress.energy.least, 2.75e-6);
      EXPECT_EQ(m->progress.energy.at, 4100);
      EXPECT_EQ(m->damping.gamma, 12.5);
      EXPECT_EQ(m->damping.force, md.damping.force);
    } else if (const auto* f = std::get_if<FireState>(&back.state.method)) {
      EXPECT_EQ(f->velocity, fire.velocity);
      EXPECT_EQ(f->angularVelocity, fire.angularVelocity);
      EXPECT_EQ(f->moved, fire.moved);
      EXPECT_EQ(f->turned, fire.turned);
      EXPECT_EQ(f->progress.residual.least, fire.progress.residual.least);
      EXPECT_EQ(f->progress.residual.at, fire.progress.residual.at);
      EXPECT_EQ(f->progress.energy.least, -1.5);
      EXPECT_EQ(f->progress.energy.at, 800);
      EXPECT_EQ(f->parameters.dt, 1e-6);
      EXPECT_EQ(f->parameters.positiveSteps, 15);
    } else {
      EXPECT_EQ(std::get<NewtonState>(back.state.method).position, newton.position);
    }
    fs::remove(file);
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

// The header: 8 bytes of magic, the uint32 version, the uint64 length, the uint64 checksum.
TEST(Checkpoint, DamagedOrForeignFilesAreRefusedWithTheReason) {
  const fs::path file = scratch("good.gpck");
  writeCheckpoint(file, Checkpoint{"p", "", {}, common(5)});
  const std::string good = bytesOf(file);
  const fs::path bad = scratch("bad.gpck");

  std::string older = good;
  const std::uint32_t version = kCheckpointVersion - 1;
  std::memcpy(older.data() + 8, &version, sizeof(version));
  writeBytes(bad, older);
  EXPECT_THAT(refusal(bad), HasSubstr(fmt::format("checkpoint format version {}, this granpile "
                                                  "reads version {}",
                                                  version, kCheckpointVersion)));
  writeBytes(bad, good.substr(0, good.size() - 3));
  EXPECT_THAT(refusal(bad), HasSubstr("truncated checkpoint"));
  std::string flipped = good;
  flipped[flipped.size() - 1] ^= 0x40;
  writeBytes(bad, flipped);
  EXPECT_THAT(refusal(bad), HasSubstr("checksum mismatch"));
  writeBytes(bad, "not a checkpoint at all, just some text that is long enough");
  EXPECT_THAT(refusal(bad), HasSubstr("not a granpile checkpoint"));
  EXPECT_THAT(refusal(scratch("missing.gpck")),
              HasSubstr("missing.gpck: cannot read the checkpoint: No such file"));
  fs::remove(file);
  fs::remove(bad);
}

}  // namespace
}  // namespace granpile
