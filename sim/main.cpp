// it2sim: the Box2D simulator of it2nav, over LCM. See docs/simulator.md.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>

#include <openssl/crypto.h>

#include "config.hpp"
#include "instance.hpp"
#include "link.hpp"
#include "options.hpp"
#include "record.hpp"

using namespace it2sim;

namespace {

void report_link(const Link& link)
{
    const Drops& d = link.drops();
    if (d.bad_crc + d.bad_tag + d.wrong_run + d.other_controller + d.unexpected_seq > 0) {
        // Undecodable ones are on the "refused motor commands" line.
        std::fprintf(stderr,
                     "warning: it2sim: dropped motor commands: %ld bad CRC, %ld wrong run id, "
                     "%ld other controller, %ld unexpected seq, %ld bad tag\n",
                     d.bad_crc, d.wrong_run, d.other_controller, d.unexpected_seq, d.bad_tag);
    }
    const Refusals& r = link.refusals();
    if (r.undecodable + r.bad_speed + r.bad_reward > 0) {
        std::fprintf(stderr,
                     "warning: it2sim: refused motor commands: %ld undecodable, %ld bad wheel "
                     "speed, %ld non-finite reward\n",
                     r.undecodable, r.bad_speed, r.bad_reward);
    }
}

// The run in lockstep over the link. Returns the exit status: 0 when every
// episode ran, 3 when the controller fell silent (the error line printed).
int run_over(Link& link, Simulation& sim, double peer_timeout_s)
{
    sim.on_event([&link](const it2sim_event& e) { link.publish(e); });
    for (;;) {
        const hal_frame& frame = sim.frame();
        if (frame.done) {
            break;
        }
        Command cmd;
        if (!link.exchange(frame, sim.pose(), Simulation::kResendS, peer_timeout_s, &cmd)) {
            std::fprintf(stderr,
                         "error: it2sim: no motor command for frame %d within %g s (is the "
                         "controller running?)\n",
                         frame.seq, peer_timeout_s);
            sim.abort();
            continue;
        }
        sim.answer(cmd);
    }
    // The done frame gets no answer, so it goes out more than once.
    for (int k = 0; k < Simulation::kDoneRepeats; ++k) {
        link.publish(sim.frame(), sim.pose());
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    sim.record().dropped = link.drops();
    return sim.record().complete ? 0 : 3;
}

int run_main(int argc, char** argv)
{
    Options opt;
    const int parsed = parse_options(argc, argv, &opt);
    if (parsed >= 0) {
        return parsed;
    }
    std::string err;
    std::unique_ptr<Instance> inst = Instance::create(opt, &err);
    if (!inst) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (opt.print_config) {
        std::printf("%s\n", config_json(opt).c_str());
        return 0;
    }
    if (opt.check) {
        const Map& map = inst->map();
        std::printf("%s: ok: \"%s\", %g x %g m, %zu obstacles\n", opt.map_path.c_str(),
                    map.name.c_str(), map.width, map.height, map.obstacles.size());
        return 0;
    }

    // Without a key anyone on the bus can drive the robot: only on request.
    if (!opt.key_file.empty() && opt.insecure) {
        std::fprintf(stderr, "error: it2sim: --key-file and --insecure exclude each other\n");
        return 2;
    }
    if (opt.key_file.empty() && !opt.insecure) {
        std::fprintf(stderr, "error: it2sim: no key: pass --key-file FILE (tools/experiment "
                             "makes one per run) or --insecure\n");
        return 2;
    }
    Key key{};
    if (!opt.key_file.empty() && !read_key_file(opt.key_file, &key, &err)) {
        std::fprintf(stderr, "error: it2sim: --key-file: %s\n", err.c_str());
        return 2;
    }
    if (opt.insecure) {
        std::fprintf(stderr, "it2sim: --insecure: messages are not authenticated; anyone on "
                             "the bus can drive this run\n");
    }
    Link link(opt.lcm_url, opt.insecure ? nullptr : &key);
    OPENSSL_cleanse(key.data(), key.size());
    if (!link.good()) {
        std::fprintf(stderr, "error: it2sim: cannot open LCM provider '%s' (try scripts/lcm-net)\n",
                     opt.lcm_url.c_str());
        return 1;
    }
    const int status = run_over(link, inst->sim(), opt.peer_timeout_s);
    report_link(link);

    if (!opt.out_path.empty() && !write_report(opt.out_path, inst->run_info(), inst->sim().record())) {
        std::fprintf(stderr, "error: it2sim: cannot write %s: %s\n", opt.out_path.c_str(),
                     std::strerror(errno));
        return status != 0 ? status : 1;
    }
    return status;
}

}  // namespace

int main(int argc, char** argv)
{
    try {
        return run_main(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: it2sim: %s\n", e.what());
        return 1;
    }
}
