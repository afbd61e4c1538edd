#include "ramp/hal/lidar/lidar_driver.hpp"

#include <stdexcept>

#include "ramp/hal/net/pcap_source.hpp"
#include "ramp/hal/net/udp_receiver.hpp"

namespace ramp::hal {

std::unique_ptr<LidarDriver> LidarDriver::create(const LidarParams& params) {
  return std::make_unique<LidarDriver>(params, make_source(params));
}

std::unique_ptr<PacketSource> LidarDriver::make_source(const LidarParams& params) {
  std::unique_ptr<PacketSource> source;
  if (params.source == LidarSourceKind::kPcap) {
    if (params.pcap_file.empty()) throw std::invalid_argument("lidar: source pcap needs pcap_file");
    source = std::make_unique<PcapSource>(params.pcap_file, params.replay_rate);
  } else {
    UdpReceiverConfig c;
    c.bind_address = params.bind_address;
    c.ports = {params.data_port};
    if (params.position_port != 0) c.ports.push_back(params.position_port);
    c.receive_buffer_bytes = params.receive_buffer_bytes;
    c.batch = params.recv_batch;
    c.poll_timeout_ms = params.poll_timeout_ms;
    source = std::make_unique<UdpReceiver>(c);
  }
  return source;
}

LidarDriver::LidarDriver(const LidarParams& params, std::unique_ptr<PacketSource> source)
    : params_(params), source_(std::move(source)) {
  if (params.model == LidarModel::kOuster) {
    if (params.metadata_file.empty()) {
      throw std::invalid_argument("lidar: model ouster needs metadata_file (the sensor's JSON)");
    }
    ouster_.emplace(params, load_ouster_metadata(params.metadata_file));
  } else {
    velodyne_.emplace(params, params.calibration_file.empty()
                                  ? builtin_calibration(params.model)
                                  : load_velodyne_calibration(params.calibration_file));
  }
  for (const auto& s : params.allowed_sources) {
    std::uint32_t ip = 0;
    if (!parse_ipv4(s.c_str(), ip)) throw std::invalid_argument("lidar: bad allowed source " + s);
    allowed_.push_back(ip);
  }
}

ScanAssembler& LidarDriver::assembler() noexcept {
  return velodyne_ ? velodyne_->assembler() : ouster_->assembler();
}

LidarCounters LidarDriver::counters() const noexcept {
  // A snapshot, not a reference: the caller may be another thread than the
  // decoding one, and this adds the driver's own allowlist count.
  LidarCounters c = velodyne_ ? velodyne_->counters() : ouster_->counters();
  c.wrong_source += wrong_source_.load();
  return c;
}

void LidarDriver::deliver(LidarConsumer& consumer) noexcept {
  ScanAssembler& a = assembler();
  if (a.slice_ready()) consumer.on_slice(a.take_slice());
  if (a.scan_ready()) {
    const core::ScanSlice s = a.take_scan();
    consumer.on_scan(s, a.completed_info());
  }
}

LidarDriver::Poll LidarDriver::poll(LidarConsumer& consumer, int max_packets) noexcept {
  if (ended_) return Poll::kEnd;
  Datagram d;
  int handled = 0;
  while (handled < max_packets) {
    const PacketSource::Status st = source_->next(d);
    if (st == PacketSource::Status::kEnd) {
      if (velodyne_) velodyne_->flush();
      if (ouster_) ouster_->flush();
      deliver(consumer);
      ended_ = true;
      return Poll::kEnd;
    }
    if (st == PacketSource::Status::kError) return Poll::kError;
    if (st == PacketSource::Status::kIdle) return handled > 0 ? Poll::kPackets : Poll::kIdle;
    ++handled;
    if (!allowed_.empty()) {
      bool ok = false;
      for (std::uint32_t ip : allowed_) ok |= ip == d.src_ip;
      if (!ok) {
        ++wrong_source_;
        continue;
      }
    }
    if (d.dst_port == params_.data_port) {
      if (velodyne_)
        velodyne_->decode(d.payload, d.size, d.stamp_s);
      else
        ouster_->decode(d.payload, d.size, d.stamp_s);
      deliver(consumer);
    } else if (params_.position_port != 0 && d.dst_port == params_.position_port && velodyne_) {
      VelodynePosition pos;
      if (velodyne_->decode_position(d.payload, d.size, pos)) consumer.on_position(pos);
    }
  }
  return Poll::kPackets;
}

}  // namespace ramp::hal
