#include "firmware_app/topology/Deployment.hpp"

#include <cstdlib>

namespace explorb::app {

Deployment::Deployment(const Options& options) : options_(options) {
  // The table is the single source; the configuration may only turn OS privileges off.
  for (std::size_t w = 0; w < workers_.size(); ++w) {
    workers_[w] = table::kWorkers[w];
    if (!options.realtime.schedFifo) workers_[w].priority = 0;
    if (!options.realtime.cpuAffinity) workers_[w].cpu = -1;
  }
  scheduler_ = std::make_unique<rt::Scheduler>(workers_, table::kTasks);
  pool_ = std::make_unique<DemoPool>(static_cast<std::uint32_t>(table::kDemoPayloadPool.capacity),
                                     std::size_t{options.demo.payloadKiB} * 1024);
  samples_ = std::make_unique<DemoQueue>(table::kDemoSamples.capacity);
  producer_ = std::make_unique<DemoProducerTask>(*pool_, *samples_, scheduler_->notifier("demo_consumer"));
  consumer_ = std::make_unique<DemoConsumerTask>(*samples_);
}

std::string Deployment::start() {
  if (!scheduler_->tableErrors().empty()) return "task table: " + scheduler_->tableErrors().front();
  if (!scheduler_->bind("heartbeat", heartbeat_) || !scheduler_->bind("demo_producer", *producer_) ||
      !scheduler_->bind("demo_consumer", *consumer_)) {
    return "the task table lacks a task the deployment binds";
  }
  scheduler_->setOverrunHook({&Deployment::onOverrun, this});
  processSteps_ = rt::setupProcess({options_.realtime.lockMemory,
                                    std::size_t{options_.realtime.prefaultHeapMiB} << 20,
                                    options_.realtime.cpuLatencyQos});
  processSteps_.push_back(startDds());
  return scheduler_->start();
}

rt::StepResult Deployment::startDds() {
  rt::StepResult r{"DDS participant on domain " + std::to_string(options_.dds.domainId), false, {}};
  auto created = dds::Participant::create({options_.dds.domainId, options_.dds.deploymentXml});
  if (auto* s = std::get_if<dds::Status>(&created)) {
    r.message = "refused: " + s->message() + "; no telemetry";
    return r;
  }
  participant_.emplace(std::move(std::get<dds::Participant>(created)));
  r.ok = true;
  r.message = options_.dds.deploymentXml.empty() ? "embedded localhost-only configuration"
                                                 : "embedded configuration + dds.deployment_xml";
  if (std::getenv("CYCLONEDDS_URI") != nullptr) r.message += " + CYCLONEDDS_URI";
  return r;
}

void Deployment::stop() noexcept {
  scheduler_->stop();
  // End of stream: the workers are joined, so the consumer drains what is still queued here, and
  // every payload is back in its pool before anything is destroyed.
  consumer_->run(rt::TaskContext{rt::monotonicNow(), rt::monotonicNow()});
}

void Deployment::onOverrun(void* self, const rt::TaskSpec& task, rt::Nanos exec) noexcept {
  auto& d = *static_cast<Deployment*>(self);
  if (!d.overruns_.try_push(OverrunEvent{&task, exec})) d.overrunsLost_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace explorb::app
