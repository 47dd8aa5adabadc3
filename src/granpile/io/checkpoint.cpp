#include "granpile/io/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <type_traits>
#include <variant>

#include "granpile/core/errors.hpp"
#include "granpile/io/atomic_file.hpp"
#include "granpile/io/input_file.hpp"

namespace granpile {
namespace {

constexpr char kMagic[8] = {'G', 'R', 'A', 'N', 'P', 'C', 'K', '1'};
constexpr std::size_t kHeaderSize = 8 + 4 + 8 + 8;

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_ += s;
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  std::string getString() {
    const auto n = count(1);
    return std::string(take(n), n);
  }
  template <class T>
  std::vector<T> getVector() {
    const auto n = count(sizeof(T));
    std::vector<T> v(n);
    const char* bytes = take(n * sizeof(T));
    if (n > 0) std::memcpy(v.data(), bytes, n * sizeof(T));  // an empty vector's data() may be null
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] void fail(std::string_view what) const {
    throw InputError(fmt::format("{}: corrupt checkpoint ({})", path_, what));
  }

 private:
  std::size_t count(std::size_t elementSize) {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / elementSize) fail("a length field runs past the end");
    return static_cast<std::size_t>(n);
  }
  const char* take(std::size_t n) {
    if (n > bytes_.size() - at_) fail("the payload ends early");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
  const std::string& path_;
};

// The method's part of a state: a tag, then its fields.
enum class MethodTag : std::uint8_t { Md = 0, Fire = 1, Newton = 2 };

void putMethod(Writer& w, const MdState& md) {
  w.put(MethodTag::Md);
  for (const auto& r : md.gear) w.put(r);
  for (const auto& r : md.spin) w.put(r);
  w.put<std::int64_t>(md.keRisingChecks);
  w.put(md.previousKineticEnergy);
  w.put(md.previousTotalEnergy);
  w.put(md.progress);
  const DampingState& d = md.damping;
  w.put(d.gamma);
  w.put<std::int64_t>(d.measuredAt);
  w.put(d.position);
  w.put(d.force);
  w.put(d.angle);
  w.put(d.torque);
}
void putMethod(Writer& w, const FireState& fire) {
  w.put(MethodTag::Fire);
  w.put(fire.position);
  w.put(fire.velocity);
  w.put(fire.angle);
  w.put(fire.angularVelocity);
  w.put(fire.moved);
  w.put(fire.turned);
  w.put(fire.parameters);
  w.put(fire.progress);
}
void putMethod(Writer& w, const NewtonState& newton) {
  w.put(MethodTag::Newton);
  w.put(newton.position);
}

void putState(Writer& w, const RelaxState& s) {
  w.put<std::int64_t>(s.step);
  w.put<std::int64_t>(s.stage);
  w.put(s.neighbors.pairs);
  w.put(s.neighbors.springs);
  w.put(s.neighbors.builtAt);
  w.put<std::int64_t>(s.neighbors.builds);
  std::visit([&](const auto& method) { putMethod(w, method); }, s.method);
}

MdState getMd(Reader& r) {
  MdState md;
  for (auto& g : md.gear) g = r.getVector<Vec2>();
  for (auto& a : md.spin) a = r.getVector<double>();
  md.keRisingChecks = r.get<std::int64_t>();
  md.previousKineticEnergy = r.get<double>();
  md.previousTotalEnergy = r.get<double>();
  md.progress = r.get<RelaxProgress>();
  DampingState& d = md.damping;
  d.gamma = r.get<double>();
  d.measuredAt = r.get<std::int64_t>();
  d.position = r.getVector<Vec2>();
  d.force = r.getVector<Vec2>();
  d.angle = r.getVector<double>();
  d.torque = r.getVector<double>();
  return md;
}
FireState getFire(Reader& r) {
  FireState fire;
  fire.position = r.getVector<Vec2>();
  fire.velocity = r.getVector<Vec2>();
  fire.angle = r.getVector<double>();
  fire.angularVelocity = r.getVector<double>();
  fire.moved = r.getVector<Vec2>();
  fire.turned = r.getVector<double>();
  fire.parameters = r.get<FireParameters>();
  fire.progress = r.get<RelaxProgress>();
  return fire;
}

RelaxState getState(Reader& r) {
  RelaxState s;
  s.step = r.get<std::int64_t>();
  s.stage = r.get<std::int64_t>();
  s.neighbors.pairs = r.getVector<IndexPair>();
  s.neighbors.springs = r.getVector<ContactSpring>();
  s.neighbors.builtAt = r.getVector<Vec2>();
  s.neighbors.builds = r.get<std::int64_t>();
  switch (r.get<MethodTag>()) {
    case MethodTag::Md:
      s.method = getMd(r);
      break;
    case MethodTag::Fire:
      s.method = getFire(r);
      break;
    case MethodTag::Newton:
      s.method = NewtonState{r.getVector<Vec2>()};
      break;
    default:
      r.fail("an unknown relaxation method");
  }
  return s;
}

template <class T>
void hashArray(std::uint64_t& h, const std::vector<T>& values) {
  const std::string_view bytes(reinterpret_cast<const char*>(values.data()),
                               values.size() * sizeof(T));
  h ^= fnv1a(bytes);
  h *= 1099511628211ull;
}

}  // namespace

std::uint64_t pileFingerprint(const ParticleStore& p) {
  std::uint64_t h = 14695981039346656037ull ^ p.size();
  hashArray(h, p.radius);
  hashArray(h, p.mass);
  hashArray(h, p.invMass);
  hashArray(h, p.shapeIndex);
  hashArray(h, p.layer);
  return h == 0 ? 1 : h;  // 0 means "not recorded"
}

void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& c) {
  Writer payload;
  payload.put(c.scenarioSource);
  payload.put(c.scenarioText);
  payload.put<std::uint64_t>(c.overrides.size());
  for (const auto& o : c.overrides) payload.put(o);
  putState(payload, c.state);
  payload.put(c.pile);

  Writer file;
  file.bytes().append(kMagic, sizeof(kMagic));
  file.put(kCheckpointVersion);
  file.put<std::uint64_t>(payload.bytes().size());
  file.put(fnv1a(payload.bytes()));
  file.bytes() += payload.bytes();
  writeFileAtomically(path, file.bytes());
}

Checkpoint readCheckpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  // A checkpoint holds a few arrays per particle: a bound far above any pile's.
  const std::string bytes = readInputFile(path, "checkpoint", std::size_t{8} << 30);
  if (bytes.size() < kHeaderSize || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(fmt::format("{}: not a granpile checkpoint", name));
  }
  Reader header(std::string_view(bytes).substr(sizeof(kMagic), kHeaderSize - sizeof(kMagic)), name);
  const auto version = header.get<std::uint32_t>();
  const auto length = header.get<std::uint64_t>();
  const auto checksum = header.get<std::uint64_t>();
  if (version != kCheckpointVersion) {
    throw InputError(fmt::format("{}: checkpoint format version {}, this granpile reads version {}",
                                 name, version, kCheckpointVersion));
  }
  const std::string_view payload = std::string_view(bytes).substr(kHeaderSize);
  if (payload.size() != length) {
    throw InputError(fmt::format("{}: truncated checkpoint ({} of {} payload bytes)", name,
                                 payload.size(), length));
  }
  if (fnv1a(payload) != checksum) {
    throw InputError(fmt::format("{}: corrupt checkpoint (checksum mismatch)", name));
  }
  Reader r(payload, name);
  Checkpoint c;
  c.scenarioSource = r.getString();
  c.scenarioText = r.getString();
  const auto overrides = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < overrides && k < payload.size(); ++k)
    c.overrides.push_back(r.getString());
  c.state = getState(r);
  c.pile = r.get<std::uint64_t>();
  if (!r.done()) throw InputError(fmt::format("{}: corrupt checkpoint (trailing bytes)", name));
  return c;
}

}  // namespace granpile
