#include "ramp/hal/lidar/velodyne_decoder.hpp"

#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "ramp/hal/lidar/velodyne_wire.hpp"

namespace ramp::hal {
namespace {

constexpr int kFullTurnCdeg = 36000;
// Azimuth steps larger than this between firing groups are not rotation
// (the fastest model, 20 Hz, moves < 1 deg per VLP-16 block pair).
constexpr int kMaxPlausibleStepCdeg = 300;

// sin/cos of every 0.01 deg, as the drivers do: the firing azimuth is
// rounded to the packet's own resolution before rotating.
struct TrigTable {
  float cos_v[kFullTurnCdeg];
  float sin_v[kFullTurnCdeg];
  TrigTable() {
    for (int i = 0; i < kFullTurnCdeg; ++i) {
      const double a = i * std::numbers::pi / 18000.0;
      cos_v[i] = static_cast<float>(std::cos(a));
      sin_v[i] = static_cast<float>(std::sin(a));
    }
  }
};
const TrigTable& trig() {
  static const TrigTable table;  // immutable after construction
  return table;
}

std::uint8_t product_of(LidarModel m) {
  switch (m) {
    case LidarModel::kVlp16:
      return velodyne::kProductVlp16;
    case LidarModel::kVlp32c:
      return velodyne::kProductVlp32c;
    case LidarModel::kHdl32e:
      return velodyne::kProductHdl32e;
    default:
      throw std::invalid_argument("VelodyneDecoder: model is not a Velodyne");
  }
}

// Points per scan at the slowest rotation (5 Hz), dual return, plus margin.
std::size_t scan_capacity(LidarModel m) {
  const std::size_t lasers = m == LidarModel::kVlp16 ? 16 : 32;
  const double firing_us = m == LidarModel::kHdl32e ? 46.08 : 55.296;
  return static_cast<std::size_t>(lasers * 2 * (200000.0 / firing_us) * 1.1);
}

std::uint32_t load_u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

VelodyneDecoder::VelodyneDecoder(const LidarParams& params, VelodyneCalibration calibration)
    : model_(params.model),
      product_(product_of(params.model)),
      lasers_per_firing_(params.model == LidarModel::kVlp16 ? 16 : 32),
      distance_unit_m_(params.model == LidarModel::kVlp32c ? 0.004f : 0.002f),
      firing_period_us_(params.model == LidarModel::kHdl32e ? 46.08 : 55.296),
      laser_spacing_us_(params.model == LidarModel::kHdl32e ? 1.152 : 2.304),
      paired_firing_(params.model == LidarModel::kVlp32c),
      cut_cdeg_(static_cast<int>(std::lround(params.cut_angle_deg * 100.0)) % kFullTurnCdeg),
      slice_cdeg_(static_cast<int>(std::lround(params.slice_deg * 100.0))),
      min_range_m_(static_cast<float>(params.min_range_m)),
      max_range_m_(static_cast<float>(params.max_range_m)),
      check_product_(params.check_product_byte),
      assembler_(scan_capacity(params.model)) {
  if (static_cast<int>(calibration.lasers.size()) != velodyne_laser_count(model_)) {
    throw std::invalid_argument(
        "VelodyneDecoder: calibration has " + std::to_string(calibration.lasers.size()) +
        " lasers, model needs " + std::to_string(velodyne_laser_count(model_)));
  }
  if (slice_cdeg_ <= 0) slice_cdeg_ = kFullTurnCdeg;
  for (std::size_t i = 0; i < calibration.lasers.size(); ++i) {
    const auto& c = calibration.lasers[i];
    lasers_[i] = {static_cast<float>(std::cos(c.vert_correction_rad)),
                  static_cast<float>(std::sin(c.vert_correction_rad)),
                  static_cast<float>(std::cos(c.rot_correction_rad)),
                  static_cast<float>(std::sin(c.rot_correction_rad)),
                  static_cast<float>(c.dist_correction_m),
                  static_cast<float>(c.vert_offset_m),
                  static_cast<float>(c.horiz_offset_m),
                  static_cast<std::uint16_t>(c.ring)};
  }
  (void)trig();  // build the table now, not on the first packet
}

void VelodyneDecoder::open_scan(std::uint32_t toh_us, double offset_us, double stamp_s) noexcept {
  scan_open_ = true;
  scan_toh_us_ = toh_us;
  scan_offset_us_ = offset_us;
  scan_start_s_ = stamp_s + offset_us * 1e-6;
  coverage_cdeg_ = 0.0;
  prev_slice_ = -1;
  assembler_.set_open_start_s(scan_start_s_);
}

void VelodyneDecoder::close_scan() noexcept {
  assembler_.mark_slice();
  const double cov = coverage_cdeg_ / 100.0;
  assembler_.close(scan_start_s_, cov, cov >= 350.0);
  ++counters_.scans;
  scan_open_ = false;
}

// Packets come every 0.55-1.33 ms (HDL-32E .. VLP-16) by the sensor's own
// clock; a gap longer than a whole turn at 10 Hz (100 ms) is a silence, not
// lost packets (the nebula VLP-32C capture has four 50 ms gaps inside scans
// that its reference driver keeps whole): the azimuth may go on
// where it stopped (a silence of whole turns), and without this the scan open
// before it would take the points after it, seen from wherever the robot has
// got to, and one scan would span seconds (tests/hal ASilenceEndsTheOpenScan).
// Backward jumps are the azimuth checks' business (late / out of order).
void VelodyneDecoder::end_scan_at_silence(std::uint32_t toh_us) noexcept {
  constexpr std::uint32_t kHourUs = 3600000000u;
  const bool had = have_last_toh_;
  const std::uint32_t gap_us = (toh_us + kHourUs - last_toh_us_) % kHourUs;
  last_toh_us_ = toh_us;
  have_last_toh_ = true;
  if (!had || gap_us <= kSensorSilenceUs || gap_us >= kHourUs / 2) return;
  ++counters_.silences;
  flush();
  prev_rel_cdeg_ = -1;  // nothing to cut against: the next firing opens a scan
  last_block_az_ = -1;  // and is no azimuth gap
}

void VelodyneDecoder::flush() noexcept {
  if (scan_open_ && assembler_.open_count() > 0) close_scan();
  scan_open_ = false;
}

// The stages: the packet's checks, its continuity with the previous one, then
// per block group its azimuth step and per firing the scan cut and slicing
// before the firing's points.
DecodeStatus VelodyneDecoder::decode(const std::uint8_t* data, std::size_t size,
                                     double stamp_s) noexcept {
  ++counters_.packets;
  velodyne::DataPacket pkt;
  if (const DecodeStatus s = check_packet(data, size, pkt); s != DecodeStatus::kOk) return s;
  return_mode_ = pkt.return_mode;
  const bool dual = pkt.return_mode == velodyne::kReturnDual;
  const int stride = dual ? 2 : 1;
  const int groups = velodyne::kBlocksPerPacket / stride;
  const int firings_per_block = lasers_per_firing_ == 16 ? 2 : 1;
  const double group_us = firings_per_block * firing_period_us_;
  const std::uint32_t toh_us = load_u32(data + 1200);
  end_scan_at_silence(toh_us);
  if (late_packet(pkt)) {
    ++counters_.late_packets;
    return DecodeStatus::kLate;
  }
  PointCursor cur{assembler_.open_data(), assembler_.open_count(), assembler_.capacity(), 0, 0};
  for (int g = 0; g < groups; ++g) {
    const int b = g * stride;
    const int az = pkt.blocks[b].azimuth_cdeg;
    const int diff = group_step(pkt, g, groups, stride);
    const double group_start_us = g * group_us;
    for (int f = 0; f < firings_per_block; ++f) {
      // Scan cut and slicing follow the azimuth of the firing, so a firing
      // (all lasers of one sequence) never straddles two scans.
      const int fa = az + (diff * f) / firings_per_block;
      const double firing_us = group_start_us + f * firing_period_us_;
      cut_and_slice(fa, toh_us, firing_us, stamp_s, cur);
      const Firing firing{b, f, az, diff, group_us, group_start_us};
      emit_firing(pkt, firing, dual, stride, toh_us, cur);
    }
  }
  assembler_.set_open_count(cur.n);
  counters_.points_dropped_full += cur.dropped;
  counters_.points += cur.produced;
  ++counters_.decoded;
  return DecodeStatus::kOk;
}

// Size, block flags and azimuths, product byte (a mismatch counted, refused
// only with check_product_byte); copies the packet into pkt.
DecodeStatus VelodyneDecoder::check_packet(const std::uint8_t* data, std::size_t size,
                                           velodyne::DataPacket& pkt) noexcept {
  if (data == nullptr || size != velodyne::kDataPacketBytes) {
    ++counters_.wrong_size;
    return DecodeStatus::kWrongSize;
  }
  std::memcpy(&pkt, data, sizeof pkt);  // aligned copy, cheaper than unaligned reads
  for (const auto& b : pkt.blocks) {
    if (b.flag != velodyne::kBlockFlag || b.azimuth_cdeg >= kFullTurnCdeg) {
      ++counters_.bad_block_flag;
      return DecodeStatus::kBadBlockFlag;
    }
  }
  if (pkt.product != product_) {
    ++counters_.product_mismatch;
    if (check_product_) return DecodeStatus::kProductMismatch;
  }
  return DecodeStatus::kOk;
}

// Packet-level continuity: the first block should follow the previous
// packet's last block by about one step. Counts out-of-order packets and
// azimuth gaps; true for a late packet (not counted here).
bool VelodyneDecoder::late_packet(const velodyne::DataPacket& pkt) noexcept {
  const int first_az = pkt.blocks[0].azimuth_cdeg;
  if (last_block_az_ >= 0) {
    const int d = (first_az - last_block_az_ + kFullTurnCdeg) % kFullTurnCdeg;
    if (d > kFullTurnCdeg / 2) {
      // Backwards. Just after a cut, an old packet from before the cut is
      // late: it belongs to the scan already handed out.
      const int rel = (first_az - cut_cdeg_ + kFullTurnCdeg) % kFullTurnCdeg;
      if (scan_open_ && rel > prev_rel_cdeg_ && rel - prev_rel_cdeg_ > kFullTurnCdeg / 2) {
        return true;
      }
      ++counters_.out_of_order;
    } else if (last_diff_cdeg_ > 0 && d > 3 * last_diff_cdeg_ + 10) {
      ++counters_.azimuth_gaps;
    }
  }
  last_block_az_ = pkt.blocks[velodyne::kBlocksPerPacket - 1].azimuth_cdeg;
  return false;
}

// Azimuth step from block group g to the next; an implausible step keeps the
// previous one, and the last group extrapolates with the previous step.
int VelodyneDecoder::group_step(const velodyne::DataPacket& pkt, int g, int groups,
                                int stride) noexcept {
  if (g + 1 >= groups) return last_diff_cdeg_;
  const int b = g * stride;
  int diff = (pkt.blocks[b + stride].azimuth_cdeg - pkt.blocks[b].azimuth_cdeg + kFullTurnCdeg) %
             kFullTurnCdeg;
  if (diff > kMaxPlausibleStepCdeg) diff = last_diff_cdeg_;
  last_diff_cdeg_ = diff;
  return diff;
}

// Before a firing at azimuth fa: close the scan where the azimuth crossed the
// cut (the rest goes into the new scan), add to the coverage, open a scan if
// none is, and mark a slice where the firing enters a new one.
void VelodyneDecoder::cut_and_slice(int fa, std::uint32_t toh_us, double firing_us, double stamp_s,
                                    PointCursor& cur) noexcept {
  const int rel = (fa - cut_cdeg_ + kFullTurnCdeg) % kFullTurnCdeg;
  if (prev_rel_cdeg_ >= 0 && scan_open_) {
    if (rel < prev_rel_cdeg_ && prev_rel_cdeg_ - rel > kFullTurnCdeg / 2) {
      assembler_.set_open_count(cur.n);
      close_scan();
      // close() swapped the buffers: write the rest into the new scan.
      cur.out = assembler_.open_data();
      cur.n = 0;
    } else if (rel > prev_rel_cdeg_) {
      coverage_cdeg_ += rel - prev_rel_cdeg_;
    }
  }
  if (!scan_open_) open_scan(toh_us, firing_us, stamp_s);
  prev_rel_cdeg_ = rel;
  const int slice = rel / slice_cdeg_;
  if (slice != prev_slice_) {
    assembler_.set_open_count(cur.n);
    assembler_.mark_slice();
    prev_slice_ = slice;
  }
}

// The points of one firing: every laser's return(s), each with its own azimuth
// (interpolated over the group's step at the laser's firing time) and time.
void VelodyneDecoder::emit_firing(const velodyne::DataPacket& pkt, const Firing& fr, bool dual,
                                  int stride, std::uint32_t toh_us, PointCursor& cur) noexcept {
  const TrigTable& t = trig();
  const float unit = distance_unit_m_;
  const int b = fr.b, f = fr.f, az = fr.az, diff = fr.diff;
  const double group_us = fr.group_us, group_start_us = fr.group_start_us;
  // Seconds from the scan's first firing to this packet's first firing
  // (the top-of-hour counter wraps once an hour).
  const std::uint32_t dt_us = (toh_us + 3600000000u - scan_toh_us_) % 3600000000u;
  const double base_s = (static_cast<double>(dt_us) - scan_offset_us_) * 1e-6;
  for (int l = 0; l < lasers_per_firing_; ++l) {
    const int slot = paired_firing_ ? l / 2 : l;
    const double laser_us = slot * laser_spacing_us_;
    const double off_us = f * firing_period_us_ + laser_us;
    int az_l = az + static_cast<int>(std::lround(diff * off_us / group_us));
    if (az_l >= kFullTurnCdeg) az_l -= kFullTurnCdeg;
    const float ca = t.cos_v[az_l], sa = t.sin_v[az_l];
    const Laser& L = lasers_[l];
    // cos/sin of (azimuth - rot_correction)
    const float cr = ca * L.cos_rot + sa * L.sin_rot;
    const float sr = sa * L.cos_rot - ca * L.sin_rot;
    const float time_s =
        static_cast<float>(base_s + (group_start_us + laser_us + f * firing_period_us_) * 1e-6);
    const int ch = f * 16 + l;
    for (int r = 0; r < stride; ++r) {
      const auto& c = pkt.blocks[b + r].channels[ch];
      if (c.distance == 0) continue;
      // Dual: the second block repeats the first when both returns are
      // the same target; keep one.
      if (r == 1 && c.distance == pkt.blocks[b].channels[ch].distance) continue;
      const float d = c.distance * unit + L.dist_corr_m;
      if (d < min_range_m_ || d > max_range_m_) continue;
      const float xy = d * L.cos_vert - L.vert_off_m * L.sin_vert;
      // Driver frame (x right, y forward) rotated to REP-103.
      const float xd = xy * sr - L.horiz_off_m * cr;
      const float yd = xy * cr + L.horiz_off_m * sr;
      if (cur.n >= cur.cap) {
        ++cur.dropped;
        continue;
      }
      core::LidarPoint& p = cur.out[cur.n++];
      ++cur.produced;
      p.x_m = yd;
      p.y_m = -xd;
      p.z_m = d * L.sin_vert + L.vert_off_m * L.cos_vert;
      p.intensity = c.reflectivity;
      p.time_s = time_s;
      p.ring = L.ring;
      // Dual: even block = last return (1), odd block = strongest (0); a
      // last return that is also the strongest is kept once, as 0.
      p.return_index =
          (dual && r == 0 && c.distance != pkt.blocks[b + 1].channels[ch].distance) ? 1 : 0;
      p.reserved = 0;
    }
  }
}

bool VelodyneDecoder::decode_position(const std::uint8_t* data, std::size_t size,
                                      VelodynePosition& out) noexcept {
  ++counters_.position_packets;
  if (data == nullptr || size != velodyne::kPositionPacketBytes) {
    ++counters_.position_bad;
    return false;
  }
  velodyne::PositionPacket p;
  std::memcpy(&p, data, sizeof p);
  out.top_of_hour_us = p.top_of_hour_us;
  out.pps_status = p.pps_status;
  std::memcpy(out.nmea, p.nmea, sizeof p.nmea);
  out.nmea[sizeof p.nmea] = '\0';
  // Trim the CR/LF the sensor sends after the checksum.
  for (char& c : out.nmea) {
    if (c == '\r' || c == '\n') c = '\0';
  }
  return true;
}

}  // namespace ramp::hal
