// A DCP slave built on DCPLib (github.com/modelica/DCPLib), standing in for a rig whose
// vendor reached for the standard's public implementation. It reads its slave description
// with DCPLib's own reader, so it also checks that DCPLib accepts the description.
//
// Dynamics (exactly recomputable by a test): for each joint i in {1, 2}, with the inputs
// held over a step of dt = steps * resolution seconds,
//     dtheta_i += dt * (u_i + d_i);   theta_i += dt * dtheta_i;
// starting from 0. Inputs u1, u2, d1, d2 and outputs theta1, theta2, dtheta1, dtheta2 are
// found by name in the description (a missing input reads 0, a missing output is skipped);
// every other output reads 0. With --trace, each step appends "k,u1,u2,theta1,theta2,alpha" to
// a file (the inputs the step used, and the parameter alpha as the step found it: 0 when the
// description has none), so a test can tell a stale step from a wrong one, and see when a
// DAT_parameter reached DCPLib.
//
// usage: dcplib_rig_slave --dcpx FILE --port P [--host H] [--max-seconds S] [--trace FILE]
//          [--verbose 1]   (DCPLib's own log on stdout)
// Prints "listening on H:P" once the socket is open; exits after --max-seconds (default 60).
// (the include order of DCPLib's own examples: its headers are not self-contained)
#include <dcp/helper/Helper.hpp>
#include <dcp/log/OstreamLog.hpp>
#include <dcp/logic/DcpManagerSlave.hpp>
#include <dcp/model/pdu/DcpPduFactory.hpp>
#include <dcp/driver/ethernet/udp/UdpDriver.hpp>
#include <dcp/xml/DcpSlaveDescriptionReader.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <chrono>

static const char *arg(int argc, char **argv, const char *name, const char *fallback) {
    for (int i = 1; i + 1 < argc; i++)
        if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
    return fallback;
}

struct Rig {
    DcpManagerSlave *manager = nullptr;
    std::map<std::string, uint64_t> in_vr, out_vr;
    std::map<std::string, float64_t *> in, out;
    bool has_alpha = false;
    uint64_t alpha_vr = 0;
    float64_t *alpha = nullptr;
    std::vector<float64_t *> all_outputs;
    std::vector<uint64_t> output_vrs;
    uint32_t num = 1, den = 1000;
    double th[2] = {0, 0}, dth[2] = {0, 0};
    long k = 0;
    FILE *trace = nullptr;

    double input(const char *name) {
        auto it = in.find(name);
        return it == in.end() || it->second == nullptr ? 0.0 : *it->second;
    }
    void put(const char *name, double x) {
        auto it = out.find(name);
        if (it != out.end() && it->second != nullptr) *it->second = x;
    }
    void publish() {
        put("theta1", th[0]); put("theta2", th[1]);
        put("dtheta1", dth[0]); put("dtheta2", dth[1]);
    }
    void configure() {
        in.clear(); out.clear();
        for (auto &p : in_vr) in[p.first] = manager->getInput<float64_t *>(p.second);
        for (auto &p : out_vr) out[p.first] = manager->getOutput<float64_t *>(p.second);
        alpha = has_alpha ? manager->getParameter<float64_t *>(alpha_vr) : nullptr;
        for (uint64_t vr : output_vrs) {
            float64_t *o = manager->getOutput<float64_t *>(vr);
            if (o != nullptr) *o = 0.0;
        }
        th[0] = th[1] = dth[0] = dth[1] = 0.0;
        k = 0;
    }
    void initialize() { publish(); }
    void step(uint64_t steps) {
        double dt = (double) num / (double) den * (double) steps;
        double u[2] = {input("u1") + input("d1"), input("u2") + input("d2")};
        for (int i = 0; i < 2; i++) {
            dth[i] = dth[i] + dt * u[i];
            th[i] = th[i] + dt * dth[i];
        }
        publish();
        k++;
        if (trace) {
            std::fprintf(trace, "%ld,%.17g,%.17g,%.17g,%.17g,%.17g\n", k, input("u1"), input("u2"), th[0], th[1],
                         alpha == nullptr ? 0.0 : *alpha);
            std::fflush(trace);
        }
    }
};

int main(int argc, char **argv) {
    const char *path = arg(argc, argv, "--dcpx", nullptr);
    const char *host = arg(argc, argv, "--host", "127.0.0.1");
    int port = std::atoi(arg(argc, argv, "--port", "0"));
    double max_seconds = std::atof(arg(argc, argv, "--max-seconds", "60"));
    const char *trace = arg(argc, argv, "--trace", nullptr);
    bool verbose = std::strcmp(arg(argc, argv, "--verbose", "0"), "1") == 0;
    if (path == nullptr || port <= 0 || port > 65535) {
        std::fprintf(stderr, "usage: %s --dcpx FILE --port P [--host H] [--max-seconds S] [--trace FILE]\n", argv[0]);
        return 2;
    }
    std::shared_ptr<SlaveDescription_t> desc;
    try {
        desc = readSlaveDescription(path);
    } catch (std::exception &e) {
        std::fprintf(stderr, "DCPLib refuses %s: %s\n", path, e.what());
        return 1;
    }
    if (desc == nullptr) {
        std::fprintf(stderr, "DCPLib refuses %s\n", path);
        return 1;
    }
    Rig rig;
    if (trace) rig.trace = std::fopen(trace, "w");
    for (auto &v : desc->Variables) {
        if (v.Input != nullptr) rig.in_vr[v.name] = v.valueReference;
        if (v.Parameter != nullptr && v.name == "alpha") {
            rig.has_alpha = true;
            rig.alpha_vr = v.valueReference;
        }
        if (v.Output != nullptr) {
            rig.output_vrs.push_back(v.valueReference);
            rig.out_vr[v.name] = v.valueReference;
        }
    }
    UdpDriver driver(host, (uint16_t) port);
    DcpManagerSlave manager(*desc, driver.getDcpDriver());
    rig.manager = &manager;
    manager.setConfigureCallback<SYNC>([&rig]() { rig.configure(); });
    manager.setInitializeCallback<SYNC>([&rig]() { rig.initialize(); });
    auto step = [&rig](uint64_t steps) { rig.step(steps); };
    manager.setSynchronizingStepCallback<SYNC>(step);
    manager.setSynchronizedStepCallback<SYNC>(step);
    manager.setRunningStepCallback<SYNC>(step);
    manager.setSynchronizingNRTStepCallback<SYNC>(step);
    manager.setSynchronizedNRTStepCallback<SYNC>(step);
    manager.setRunningNRTStepCallback<SYNC>(step);
    OstreamLog log(std::cout);
    if (verbose) {
        manager.addLogListener(std::bind(&OstreamLog::logOstream, log, std::placeholders::_1));
        manager.setGenerateLogString(true);
    }
    manager.setTimeResListener<SYNC>([&rig](uint32_t n, uint32_t d) { rig.num = n; rig.den = d; });
    std::thread([max_seconds]() {
        std::this_thread::sleep_for(std::chrono::duration<double>(max_seconds));
        std::fflush(stdout);
        std::_Exit(0);
    }).detach();
    std::printf("listening on %s:%d\n", host, port);
    std::fflush(stdout);
    manager.start();
    return 0;
}
