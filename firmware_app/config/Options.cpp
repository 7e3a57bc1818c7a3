#include "firmware_app/config/Options.hpp"

namespace explorb::app {

void Options::print(std::ostream& os) const {
  auto b = [](bool v) { return v ? "true" : "false"; };
  os << "run:\n  duration_s: " << run.durationS << "\n  output_dir: \"" << run.outputDir
     << "\"\n  finish_timeout_s: " << run.finishTimeoutS << "\n"
     << "realtime:\n  lock_memory: " << b(realtime.lockMemory) << "\n  prefault_heap_mib: " << realtime.prefaultHeapMiB
     << "\n  sched_fifo: " << b(realtime.schedFifo) << "\n  cpu_affinity: " << b(realtime.cpuAffinity)
     << "\n  cpu_latency_qos: " << b(realtime.cpuLatencyQos) << "\n"
     << "dds:\n  domain_id: " << dds.domainId << "\n  deployment_xml: \"" << dds.deploymentXml << "\"\n"
     << "can:\n  transport: " << nameOf(can.transport)
     << "\n  interface: " << can.interface << "\n  udp_local_host: " << can.udpLocalHost
     << "\n  udp_local_port: " << can.udpLocalPort << "\n  udp_remote_host: " << can.udpRemoteHost
     << "\n  udp_remote_port: " << can.udpRemotePort << "\n  left_node: " << can.leftNode
     << "\n  right_node: " << can.rightNode << "\n  counts_per_rev: " << can.countsPerRev << "\n"
     << "camera:\n  width: " << camera.width << "\n  height: " << camera.height << "\n  fx: " << camera.fx
     << "\n  fy: " << camera.fy << "\n  cx: " << camera.cx << "\n  cy: " << camera.cy
     << "\n  baseline: " << camera.baseline << "\n"
     << "slam:\n  enabled: " << b(slam.enabled) << "\n  orb:\n    features: " << slam.orb.features
     << "\n    scale_factor: " << slam.orb.scaleFactor << "\n    levels: " << slam.orb.levels
     << "\n    fast_threshold: " << slam.orb.fastThreshold << "\n    fast_min_threshold: " << slam.orb.fastMinThreshold
     << "\n  vocabulary: \"" << slam.vocabulary << "\"\n  wheel_odometry: " << b(slam.wheelOdometry) << "\n"
     << "clock:\n  source: " << nameOf(clock.source) << "\n  lost_after_s: " << clock.lostAfterS << "\n"
     << "mission:\n  mode: " << nameOf(mission.mode) << "\n  route: \"" << mission.route
     << "\"\n  start_x: " << mission.startX << "\n  start_y: " << mission.startY
     << "\n  start_yaw: " << mission.startYaw << "\n  max_linear: " << mission.maxLinear
     << "\n  max_angular: " << mission.maxAngular << "\n  lost_timeout_s: " << mission.lostTimeoutS << "\n";
}

}  // namespace explorb::app
