// A DCP master built on DCPLib (github.com/modelica/DCPLib), driving a slave of this project
// (the rig emulator, or the C example on the rig slave library) as a third-party master
// would. Every wait is bounded (--timeout-ms per answer); on a refusal or a timeout it prints
// what it waited for and exits 1.
//
// usage: dcplib_master --dcpx FILE --port P --master-port M [--id N] [--mode nrt|srt]
//          --inputs a,b --outputs x,y [--steps-per-tick K] [--n N] [--heartbeat-ms H]
//          [--pause-every K --pause-ms T] [--case run|silence] [--silence-ms S] [--srt-seconds S]
//          [--out CSV] [--timeout-ms T] [--tunable NAME --tunable-at K --tunable-value X]
// Inputs at step k (1-based), input j (0-based): 0.1 * (j + 1) * sin(0.01 * k) (set at step 0
// too, for the initialisation). NRT: --out gets one row per step, "k,out1,out2,...", with the
// outputs after the step, printed with 17 significant digits. SRT: the count of output PDUs
// received over --srt-seconds.
// --tunable: the slave's tunable parameter NAME (float64) is configured with
// CFG_tunable_parameter (param id 0) and CFG_param_network_information (the control port), and
// set to X with one DAT_parameter sent before the inputs of step K (once, as DCPLib's master
// sends parameters).
// Cases: run (stop, deregister), silence (no PDU at all for --silence-ms, then INF_state,
// INF_error, STC_reset, STC_deregister: the standard recovery).
// (the include order of DCPLib's own examples: its headers are not self-contained)
#include <dcp/helper/Helper.hpp>
#include <dcp/log/OstreamLog.hpp>
#include <dcp/model/pdu/DcpPduFactory.hpp>
#include <dcp/xml/DcpSlaveDescriptionReader.hpp>
#include <dcp/driver/ethernet/udp/UdpDriver.hpp>
#include <dcp/logic/DcpManagerMaster.hpp>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

static const char *arg(int argc, char **argv, const char *name, const char *fallback) {
    for (int i = 1; i + 1 < argc; i++)
        if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
    return fallback;
}

static std::vector<std::string> split(const std::string &s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

enum class Kind { Ack, Nack, StateAck, ErrorAck, Ntf, Data };

struct Ev {
    Kind kind;
    uint8_t sender;
    uint16_t seq;
    int state;
    int error;
    std::vector<uint8_t> payload;
};

struct Inbox {
    std::mutex m;
    std::condition_variable cv;
    std::deque<Ev> q;
    void push(Ev e) {
        {
            std::lock_guard<std::mutex> g(m);
            q.push_back(std::move(e));
        }
        cv.notify_all();
    }
    // the first event matching `want` (events before it are dropped), or false at the deadline
    template <class F> bool take(F want, Ev &out, int timeout_ms) {
        auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        std::unique_lock<std::mutex> lk(m);
        for (;;) {
            while (!q.empty()) {
                Ev e = std::move(q.front());
                q.pop_front();
                if (want(e)) {
                    out = std::move(e);
                    return true;
                }
            }
            if (cv.wait_until(lk, end) == std::cv_status::timeout && q.empty()) return false;
        }
    }
};

static Inbox inbox;
static int timeout_ms = 2000;
static uint8_t id = 1;
static const char *state_names[] = {"ALIVE", "CONFIGURATION", "PREPARING", "PREPARED", "CONFIGURING",
    "CONFIGURED", "INITIALIZING", "INITIALIZED", "SENDING_I", "SYNCHRONIZING", "SYNCHRONIZED",
    "RUNNING", "COMPUTING", "COMPUTED", "SENDING_D", "STOPPING", "STOPPED", "ERROR_HANDLING",
    "ERROR_RESOLVED"};

static const char *name_of(int s) { return s >= 0 && s <= 18 ? state_names[s] : "?"; }

[[noreturn]] static void fail(const std::string &what) {
    std::printf("FAIL %s\n", what.c_str());
    std::fflush(stdout);
    std::_Exit(1);
}

// waits for the answer to a request (ack, or a nack which fails the run)
static void acked(const char *what) {
    Ev e;
    if (!inbox.take([](const Ev &e) { return e.kind == Kind::Ack || e.kind == Kind::Nack; }, e, timeout_ms))
        fail(std::string(what) + ": no answer");
    if (e.sender != id) fail(std::string(what) + ": answer from sender " + std::to_string(e.sender));
    if (e.kind == Kind::Nack) {
        char b[64];
        std::snprintf(b, sizeof b, ": refused, 0x%04X", e.error);
        fail(std::string(what) + b);
    }
}

static void reach(DcpState s, const char *what) {
    Ev e;
    int want = (int) s;
    if (!inbox.take([want](const Ev &e) {
            return (e.kind == Kind::Ntf && (e.state == want || e.state == 17 || e.state == 18));
        }, e, timeout_ms))
        fail(std::string(what) + ": no notification of " + name_of(want));
    if (e.state != want) fail(std::string(what) + ": the slave went to " + name_of(e.state));
}

int main(int argc, char **argv) {
    const char *path = arg(argc, argv, "--dcpx", nullptr);
    int port = std::atoi(arg(argc, argv, "--port", "0"));
    int master_port = std::atoi(arg(argc, argv, "--master-port", "0"));
    id = (uint8_t) std::atoi(arg(argc, argv, "--id", "1"));
    std::string mode = arg(argc, argv, "--mode", "nrt");
    std::vector<std::string> inputs = split(arg(argc, argv, "--inputs", ""));
    std::vector<std::string> outputs = split(arg(argc, argv, "--outputs", ""));
    uint32_t steps = (uint32_t) std::atoi(arg(argc, argv, "--steps-per-tick", "2"));
    long n = std::atol(arg(argc, argv, "--n", "100"));
    int heartbeat_ms = std::atoi(arg(argc, argv, "--heartbeat-ms", "0"));
    long pause_every = std::atol(arg(argc, argv, "--pause-every", "0"));
    int pause_ms = std::atoi(arg(argc, argv, "--pause-ms", "0"));
    std::string which = arg(argc, argv, "--case", "run");
    int silence_ms = std::atoi(arg(argc, argv, "--silence-ms", "1000"));
    double srt_seconds = std::atof(arg(argc, argv, "--srt-seconds", "2"));
    const char *out_path = arg(argc, argv, "--out", nullptr);
    timeout_ms = std::atoi(arg(argc, argv, "--timeout-ms", "2000"));
    std::string tunable = arg(argc, argv, "--tunable", "");
    long tunable_at = std::atol(arg(argc, argv, "--tunable-at", "1"));
    double tunable_value = std::atof(arg(argc, argv, "--tunable-value", "0"));
    if (path == nullptr || port <= 0 || master_port <= 0 || outputs.empty()) {
        std::fprintf(stderr, "usage: see the head of %s's source\n", argv[0]);
        return 2;
    }
    std::thread([]() {  // a bound on the whole run, whatever happens
        std::this_thread::sleep_for(std::chrono::seconds(600));
        fail("the run took more than 600 s");
    }).detach();
    std::shared_ptr<SlaveDescription_t> desc;
    try {
        desc = readSlaveDescription(path);
    } catch (std::exception &e) {
        fail(std::string("DCPLib refuses ") + path + ": " + e.what());
    }
    auto vr_of = [&](const std::string &name, bool output) -> uint64_t {
        for (auto &v : desc->Variables)
            if (v.name == name && ((output && v.Output) || (!output && v.Input))) return v.valueReference;
        fail("no " + std::string(output ? "output " : "input ") + name + " in " + path);
    };
    auto parameter_vr = [&](const std::string &name) -> uint64_t {
        for (auto &v : desc->Variables)
            if (v.name == name && v.Parameter) return v.valueReference;
        fail("no parameter " + name + " in " + path);
    };
    const uint32_t ip = asio::ip::address_v4::from_string("127.0.0.1").to_ulong();
    UdpDriver driver("127.0.0.1", (uint16_t) master_port);
    DcpManagerMaster manager(driver.getDcpDriver());
    uint8_t net[6];
    *((uint16_t *) net) = (uint16_t) port;
    *((uint32_t *) (net + 2)) = ip;
    driver.getDcpDriver().setSlaveNetworkInformation(id, net);
    // inputs (data id 1) go to the slave's control port: one socket, one order
    driver.getDcpDriver().setTargetNetworkInformation(1, net);
    // tunable parameters (param id 0) too
    driver.getDcpDriver().setTargetParamNetworkInformation(0, net);
    manager.setAckReceivedListener<SYNC>([](uint8_t s, uint16_t q) { inbox.push({Kind::Ack, s, q, 0, 0, {}}); });
    manager.setNAckReceivedListener<SYNC>([](uint8_t s, uint16_t q, DcpError e) { inbox.push({Kind::Nack, s, q, 0, (int) e, {}}); });
    manager.setStateAckReceivedListener<SYNC>([](uint8_t s, uint16_t q, DcpState st) { inbox.push({Kind::StateAck, s, q, (int) st, 0, {}}); });
    // DCPLib's master reads RSP_error_ack as an RSP_nack (its error code at offset 6, past the
    // end of the 6-byte PDU), so its error-ack listener reports garbage: the code is taken
    // from the PDU itself, as DCPLib's own DcpPduRspErrorAck lays it out (offset 4).
    manager.setPDUListener([](DcpPdu &pdu) {
        if (pdu.getTypeId() == DcpPduType::RSP_error_ack) {
            DcpPduRspErrorAck &e = static_cast<DcpPduRspErrorAck &>(pdu);
            inbox.push({Kind::ErrorAck, e.getSender(), e.getRespSeqId(), 0, (int) e.getErrorCode(), {}});
        }
    });
    manager.setStateChangedNotificationReceivedListener<SYNC>([](uint8_t s, DcpState st) { inbox.push({Kind::Ntf, s, 0, (int) st, 0, {}}); });
    manager.setDataReceivedListener<SYNC>([](uint16_t data_id, size_t len, uint8_t *p) {
        inbox.push({Kind::Data, 0, data_id, 0, 0, std::vector<uint8_t>(p, p + len)});
    });
    std::thread receiving([&manager]() { manager.start(); });
    receiving.detach();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));

    const DcpOpMode op = mode == "srt" ? DcpOpMode::SRT : DcpOpMode::NRT;
    manager.STC_register(id, DcpState::ALIVE, convertToUUID(desc->uuid), op, 1, 0);
    acked("STC_register");
    reach(DcpState::CONFIGURATION, "STC_register");
    if (heartbeat_ms > 0) manager.enableHeartbeat(id, (uint32_t) heartbeat_ms, 1000);
    auto res = desc->TimeRes.resolutions.front();
    manager.CFG_time_res(id, res.numerator, res.denominator);
    acked("CFG_time_res");
    for (size_t j = 0; j < inputs.size(); j++) {
        manager.CFG_input(id, 1, (uint16_t) j, vr_of(inputs[j], false), DcpDataType::float64);
        acked("CFG_input");
    }
    if (!inputs.empty()) {
        manager.CFG_scope(id, 1, DcpScope::Initialization_Run_NonRealTime);
        acked("CFG_scope (inputs)");
        manager.CFG_source_network_information_UDP(id, 1, ip, (uint16_t) port);
        acked("CFG_source_network_information");
    }
    for (size_t j = 0; j < outputs.size(); j++) {
        manager.CFG_output(id, 2, (uint16_t) j, vr_of(outputs[j], true));
        acked("CFG_output");
    }
    manager.CFG_steps(id, 2, steps);
    acked("CFG_steps");
    manager.CFG_scope(id, 2, DcpScope::Initialization_Run_NonRealTime);
    acked("CFG_scope (outputs)");
    manager.CFG_target_network_information_UDP(id, 2, ip, (uint16_t) master_port);
    acked("CFG_target_network_information");
    if (!tunable.empty()) {
        manager.CFG_tunable_parameter(id, 0, 0, parameter_vr(tunable), DcpDataType::float64);
        acked("CFG_tunable_parameter");
        manager.CFG_param_network_information_UDP(id, 0, ip, (uint16_t) port);
        acked("CFG_param_network_information");
    }
    manager.STC_prepare(id, DcpState::CONFIGURATION);
    acked("STC_prepare");
    reach(DcpState::PREPARED, "STC_prepare");
    manager.STC_configure(id, DcpState::PREPARED);
    acked("STC_configure");
    reach(DcpState::CONFIGURED, "STC_configure");

    std::vector<uint8_t> in(8 * inputs.size());
    auto send_inputs = [&](long k) {
        for (size_t j = 0; j < inputs.size(); j++) {
            double u = 0.1 * (double) (j + 1) * std::sin(0.01 * (double) k);
            std::memcpy(&in[8 * j], &u, 8);
        }
        if (!inputs.empty()) manager.DAT_input_output(1, in.data(), in.size());
    };
    auto take_outputs = [&](std::vector<double> &y) {
        Ev e;
        if (!inbox.take([](const Ev &e) { return e.kind == Kind::Data && e.seq == 2; }, e, timeout_ms))
            fail("no output PDU");
        if (e.payload.size() != 8 * outputs.size()) fail("an output PDU of the wrong length");
        y.resize(outputs.size());
        for (size_t j = 0; j < outputs.size(); j++) std::memcpy(&y[j], &e.payload[8 * j], 8);
    };
    send_inputs(0);
    manager.STC_initialize(id, DcpState::CONFIGURED);
    acked("STC_initialize");
    reach(DcpState::INITIALIZED, "STC_initialize");
    manager.STC_send_outputs(id, DcpState::INITIALIZED);
    acked("STC_send_outputs (initial)");
    std::vector<double> y;
    take_outputs(y);
    reach(DcpState::CONFIGURED, "STC_send_outputs (initial)");
    manager.STC_run(id, DcpState::CONFIGURED, 0);
    acked("STC_run");
    reach(DcpState::SYNCHRONIZED, "STC_run");
    manager.STC_run(id, DcpState::SYNCHRONIZED, 0);
    acked("STC_run (second)");
    reach(DcpState::RUNNING, "STC_run (second)");

    FILE *out = out_path ? std::fopen(out_path, "w") : nullptr;
    if (op == DcpOpMode::NRT) {
        for (long k = 1; k <= n; k++) {
            if (!tunable.empty() && k == tunable_at) {
                uint8_t p[8];
                std::memcpy(p, &tunable_value, 8);
                manager.DAT_parameter(0, p, 8);
            }
            send_inputs(k);
            manager.STC_do_step(id, DcpState::RUNNING, steps);
            acked("STC_do_step");
            reach(DcpState::COMPUTED, "STC_do_step");
            manager.STC_send_outputs(id, DcpState::COMPUTED);
            acked("STC_send_outputs");
            take_outputs(y);
            reach(DcpState::RUNNING, "STC_send_outputs");
            if (out) {
                std::fprintf(out, "%ld", k);
                for (double v : y) std::fprintf(out, ",%.17g", v);
                std::fprintf(out, "\n");
            }
            if (pause_every > 0 && k % pause_every == 0)
                std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
        }
        std::printf("steps %ld\n", n);
    } else {
        double period = (double) res.numerator / (double) res.denominator * steps;
        auto t0 = std::chrono::steady_clock::now();
        long received = 0, k = 0;
        while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < srt_seconds) {
            send_inputs(++k);
            auto until = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(period * (double) k));
            Ev e;
            while (inbox.take([](const Ev &e) { return e.kind == Kind::Data && e.seq == 2; }, e,
                              std::max(0, (int) std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count())))
                received++;
            std::this_thread::sleep_until(until);
        }
        std::printf("srt steps %ld outputs %ld\n", k, received);
    }
    if (out) std::fclose(out);

    if (which == "silence") {
        if (heartbeat_ms > 0) manager.disableHeartbeat(id);
        std::this_thread::sleep_for(std::chrono::milliseconds(silence_ms));
        Ev e;
        manager.INF_state(id);
        if (!inbox.take([](const Ev &e) { return e.kind == Kind::StateAck || e.kind == Kind::Nack; }, e, timeout_ms))
            fail("INF_state after the silence: no answer");
        if (e.kind == Kind::Nack) fail("INF_state after the silence: refused");
        std::printf("after silence: state %s (sender %u)\n", name_of(e.state), (unsigned) e.sender);
        if (e.state != 18) fail("the slave is not in ERROR_RESOLVED after the silence");
        manager.INF_error(id);
        if (!inbox.take([](const Ev &e) { return e.kind == Kind::ErrorAck || e.kind == Kind::Nack; }, e, timeout_ms))
            fail("INF_error: no answer");
        if (e.kind == Kind::Nack) fail("INF_error: refused");
        std::printf("INF_error: 0x%04X\n", e.error);
        manager.STC_reset(id, DcpState::ERROR_RESOLVED);
        acked("STC_reset");
        reach(DcpState::CONFIGURATION, "STC_reset");
        std::printf("STC_reset: CONFIGURATION\n");
        manager.STC_deregister(id, DcpState::CONFIGURATION);
        acked("STC_deregister");
        reach(DcpState::ALIVE, "STC_deregister");
        std::printf("STC_deregister: ALIVE\n");
    } else {
        if (heartbeat_ms > 0) manager.disableHeartbeat(id);
        manager.STC_stop(id, DcpState::RUNNING);
        acked("STC_stop");
        reach(DcpState::STOPPED, "STC_stop");
        manager.STC_deregister(id, DcpState::STOPPED);
        acked("STC_deregister");
        reach(DcpState::ALIVE, "STC_deregister");
        std::printf("deregistered\n");
    }
    std::printf("OK\n");
    std::fflush(stdout);
    std::_Exit(0);
}
