// journal_codec.cpp: CRC-32, encoding and bounds-checked decoding of journal records.
#include "service/store/journal_codec.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstring>

namespace gyrorts::service::store {

namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

constexpr auto crc_table = make_crc_table();

using std::chrono::nanoseconds;
using time_point = std::chrono::system_clock::time_point;

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void put_i64(std::string& out, std::int64_t v) {
  put_u64(out, static_cast<std::uint64_t>(v));
}
void put_f64(std::string& out, double v) {
  put_u64(out, std::bit_cast<std::uint64_t>(v));
}
void put_str(std::string& out, const std::string& s) {
  const std::size_t n = std::min(s.size(), max_journal_string);
  put_u32(out, static_cast<std::uint32_t>(n));
  out.append(s, 0, n);
}
void put_time(std::string& out, time_point t) {
  put_i64(out, std::chrono::duration_cast<nanoseconds>(t.time_since_epoch()).count());
}

std::uint32_t get_u32_at(std::string_view b) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[static_cast<std::size_t>(i)]))
         << (8 * i);
  return v;
}

// Reads the payload; every get fails (sets ok = false) instead of reading past the end.
class reader {
 public:
  explicit reader(std::string_view b) : b_(b) {}
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == b_.size(); }

  std::uint8_t u8() {
    if (!need(1)) return 0;
    return static_cast<std::uint8_t>(b_[pos_++]);
  }
  std::uint32_t u32() {
    if (!need(4)) return 0;
    const auto v = get_u32_at(b_.substr(pos_, 4));
    pos_ += 4;
    return v;
  }
  std::uint64_t u64() {
    if (!need(8)) return 0;
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 8; ++i)
      v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string str() {
    const std::uint32_t n = u32();
    if (!need(n)) return {};
    std::string s(b_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  time_point time() {
    return time_point(std::chrono::duration_cast<time_point::duration>(nanoseconds(i64())));
  }

 private:
  bool need(std::size_t n) {
    if (!ok_ || b_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  std::string_view b_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

// Writes the prefix placeholder, lets `body` append, then fills length and CRC.
template <class Body>
void frame(std::string& out, record_type type, Body&& body) {
  const std::size_t start = out.size();
  out.append(record_prefix_size, '\0');
  out.push_back(static_cast<char>(type));
  body();
  const std::string_view b(out.data() + start + record_prefix_size,
                           out.size() - start - record_prefix_size);
  const auto len = static_cast<std::uint32_t>(b.size());
  const std::uint32_t crc = crc32(b);
  for (std::size_t i = 0; i < 4; ++i) {
    out[start + i] = static_cast<char>((len >> (8 * i)) & 0xFFu);
    out[start + 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFFu);
  }
}

std::optional<journal_entry> decode_fix(reader& r, bool with_geodetic) {
  service::fix f;
  f.station = r.str();
  f.target = r.str();
  f.setup_id = r.i64();
  f.seq = r.i64();
  f.measured_at = r.time();
  f.received_at = r.time();
  f.observation.hz = r.f64();
  f.observation.v = r.f64();
  f.observation.slope = r.f64();
  f.position.northing = r.f64();
  f.position.easting = r.f64();
  f.position.height = r.f64();
  for (auto& c : f.covariance) c = r.f64();
  for (auto& c : f.velocity) c = r.f64();
  f.smoothed.northing = r.f64();
  f.smoothed.easting = r.f64();
  f.smoothed.height = r.f64();
  f.quality = r.u32();
  if (with_geodetic) {
    f.geodetic.latitude = r.f64();
    f.geodetic.longitude = r.f64();
    f.geodetic.ellipsoidal_height = r.f64();
  }
  if (!r.ok()) return std::nullopt;
  return journal_entry(std::move(f));
}

std::optional<journal_entry> decode_event(reader& r) {
  service::station_event e;
  const std::uint8_t kind = r.u8();
  if (kind > static_cast<std::uint8_t>(service::station_event::kind::alert)) return std::nullopt;
  e.type = static_cast<service::station_event::kind>(kind);
  e.station = r.str();
  e.t = r.time();
  e.from_state = r.str();
  e.state = r.str();
  e.reason = r.str();
  e.role = r.str();
  if (!r.ok()) return std::nullopt;
  return journal_entry(std::move(e));
}

std::optional<journal_entry> decode_setup(reader& r, bool with_face) {
  service::setup_record s;
  s.id = r.i64();
  s.station = r.str();
  s.t = r.time();
  s.northing = r.f64();
  s.easting = r.f64();
  s.height = r.f64();
  s.omega = r.f64();
  s.convergence = r.f64();
  s.gyro_constant = r.f64();
  for (auto& c : s.covariance) c = r.f64();
  s.method = r.str();
  s.residuals_json = r.str();
  s.sigma0 = r.f64();
  s.quality = r.str();
  if (with_face) s.face_json = r.str();
  // What the set-up used: a setup_face record always has it; a setup record journalled before
  // these two fields existed ends here.
  if (with_face || !r.at_end()) {
    s.control_points_version = r.i64();
    s.gyro_calibration = r.i64();
  }
  if (!r.ok()) return std::nullopt;
  return journal_entry(std::move(s));
}

// Stations of a fused fix in the journal: at most this many, each cut to this many bytes (so that
// the record stays far below max_record_body).
constexpr std::uint32_t max_journal_stations = 64;
constexpr std::size_t max_journal_station_id = 256;

std::optional<journal_entry> decode_target_fix(reader& r) {
  service::target_fix f;
  f.target = r.str();
  f.seq = r.i64();
  f.t = r.time();
  f.position.northing = r.f64();
  f.position.easting = r.f64();
  f.position.height = r.f64();
  f.geodetic.latitude = r.f64();
  f.geodetic.longitude = r.f64();
  f.geodetic.ellipsoidal_height = r.f64();
  for (auto& c : f.covariance) c = r.f64();
  for (auto& c : f.velocity) c = r.f64();
  const std::uint32_t n = r.u32();
  if (!r.ok() || n > max_journal_stations) return std::nullopt;
  for (std::uint32_t i = 0; i < n; ++i) f.stations.push_back(r.str());
  f.updated_by = r.str();
  if (!r.ok()) return std::nullopt;
  return journal_entry(std::move(f));
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t seed) {
  std::uint32_t c = seed ^ 0xFFFFFFFFu;
  for (const char ch : bytes) {
    const auto b = static_cast<std::uint8_t>(ch);
    c = crc_table[(c ^ b) & 0xFFu] ^ (c >> 8);
  }
  return c ^ 0xFFFFFFFFu;
}

std::string journal_header() {
  std::string h(journal_magic);
  put_u32(h, journal_version);
  put_u32(h, 0);
  return h;
}

bool is_journal_header(std::string_view bytes) {
  return bytes.size() >= journal_header_size && bytes.substr(0, 8) == journal_magic &&
         get_u32_at(bytes.substr(8, 4)) == journal_version;
}

void encode_record(const service::fix& f, std::string& out) {
  frame(out, record_type::fix_geodetic, [&] {
    put_str(out, f.station);
    put_str(out, f.target);
    put_i64(out, f.setup_id);
    put_i64(out, f.seq);
    put_time(out, f.measured_at);
    put_time(out, f.received_at);
    put_f64(out, f.observation.hz);
    put_f64(out, f.observation.v);
    put_f64(out, f.observation.slope);
    put_f64(out, f.position.northing);
    put_f64(out, f.position.easting);
    put_f64(out, f.position.height);
    for (const double c : f.covariance) put_f64(out, c);
    for (const double c : f.velocity) put_f64(out, c);
    put_f64(out, f.smoothed.northing);
    put_f64(out, f.smoothed.easting);
    put_f64(out, f.smoothed.height);
    put_u32(out, f.quality);
    put_f64(out, f.geodetic.latitude);
    put_f64(out, f.geodetic.longitude);
    put_f64(out, f.geodetic.ellipsoidal_height);
  });
}

void encode_record(const service::station_event& e, std::string& out) {
  frame(out, record_type::event, [&] {
    out.push_back(static_cast<char>(e.type));
    put_str(out, e.station);
    put_time(out, e.t);
    put_str(out, e.from_state);
    put_str(out, e.state);
    put_str(out, e.reason);
    put_str(out, e.role);
  });
}

void encode_record(const service::setup_record& s, std::string& out) {
  frame(out, record_type::setup_face, [&] {
    put_i64(out, s.id);
    put_str(out, s.station);
    put_time(out, s.t);
    put_f64(out, s.northing);
    put_f64(out, s.easting);
    put_f64(out, s.height);
    put_f64(out, s.omega);
    put_f64(out, s.convergence);
    put_f64(out, s.gyro_constant);
    for (const double c : s.covariance) put_f64(out, c);
    put_str(out, s.method);
    put_str(out, s.residuals_json);
    put_f64(out, s.sigma0);
    put_str(out, s.quality);
    put_str(out, s.face_json);
    put_i64(out, s.control_points_version);
    put_i64(out, s.gyro_calibration);
  });
}

void encode_record(const service::target_fix& f, std::string& out) {
  frame(out, record_type::target_fix, [&] {
    put_str(out, f.target);
    put_i64(out, f.seq);
    put_time(out, f.t);
    put_f64(out, f.position.northing);
    put_f64(out, f.position.easting);
    put_f64(out, f.position.height);
    put_f64(out, f.geodetic.latitude);
    put_f64(out, f.geodetic.longitude);
    put_f64(out, f.geodetic.ellipsoidal_height);
    for (const double c : f.covariance) put_f64(out, c);
    for (const double c : f.velocity) put_f64(out, c);
    const auto n =
        static_cast<std::uint32_t>(std::min<std::size_t>(f.stations.size(), max_journal_stations));
    put_u32(out, n);
    for (std::uint32_t i = 0; i < n; ++i)
      put_str(out, f.stations[i].substr(0, max_journal_station_id));
    put_str(out, f.updated_by.substr(0, max_journal_station_id));
  });
}

void encode_record(const journal_entry& entry, std::string& out) {
  std::visit([&](const auto& value) { encode_record(value, out); }, entry);
}

std::optional<decoded_record> decode_record(std::string_view bytes) {
  if (bytes.size() < record_prefix_size) return std::nullopt;
  const std::uint32_t len = get_u32_at(bytes.substr(0, 4));
  const std::uint32_t crc = get_u32_at(bytes.substr(4, 4));
  if (len == 0 || len > max_record_body || bytes.size() - record_prefix_size < len)
    return std::nullopt;
  const std::string_view body = bytes.substr(record_prefix_size, len);
  if (crc32(body) != crc) return std::nullopt;
  reader r(body.substr(1));
  std::optional<journal_entry> entry;
  switch (static_cast<record_type>(static_cast<std::uint8_t>(body[0]))) {
    case record_type::fix:
      entry = decode_fix(r, false);
      break;
    case record_type::fix_geodetic:
      entry = decode_fix(r, true);
      break;
    case record_type::event:
      entry = decode_event(r);
      break;
    case record_type::setup:
      entry = decode_setup(r, false);
      break;
    case record_type::setup_face:
      entry = decode_setup(r, true);
      break;
    case record_type::target_fix:
      entry = decode_target_fix(r);
      break;
    default:
      return std::nullopt;
  }
  if (!entry || !r.at_end()) return std::nullopt;
  return decoded_record{std::move(*entry), record_prefix_size + len};
}

}  // namespace gyrorts::service::store
