// The C API of include/it2sim.h over Instance and Simulation. Exceptions
// stop here: a C caller gets NULL or -1.
#include "include/it2sim.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include "command.hpp"
#include "config.hpp"
#include "instance.hpp"
#include "options.hpp"

using namespace it2sim;

struct it2sim_handle {
    std::unique_ptr<Instance> inst;
    std::string config;  // config_json, kept for it2sim_config_json's pointer
    Refusals refusals;
    it2sim_event_fn fn = nullptr;
    void* user = nullptr;
};

namespace {

void copy_error(const std::string& line, char* err, size_t cap)
{
    if (err && cap > 0) {
        std::snprintf(err, cap, "%s", line.c_str());
    }
}

}  // namespace

extern "C" {

it2sim_handle* it2sim_create(int argc, const char* const argv[], char* err, size_t cap)
{
    try {
        Options opt;
        std::string line;
        if (!parse_run_options(argc, argv, &opt, &line)) {
            copy_error(line, err, cap);
            return nullptr;
        }
        auto h = std::make_unique<it2sim_handle>();
        h->inst = Instance::create(opt, &line);
        if (!h->inst) {
            copy_error(line, err, cap);
            return nullptr;
        }
        h->config = config_json(opt);
        return h.release();
    } catch (const std::exception& e) {
        copy_error(std::string("error: it2sim: ") + e.what(), err, cap);
        return nullptr;
    }
}

void it2sim_destroy(it2sim_handle* sim)
{
    delete sim;
}

const char* it2sim_config_json(const it2sim_handle* sim)
{
    return sim ? sim->config.c_str() : nullptr;
}

void it2sim_run_events(it2sim_handle* sim, it2sim_event_fn fn, void* user)
{
    if (!sim) {
        return;
    }
    sim->fn = fn;
    sim->user = user;
    Simulation::EventSink sink;
    if (fn) {
        sink = [sim](const it2sim_event& e) { sim->fn(&e, sim->user); };
    }
    sim->inst->sim().on_event(sink);
}

int it2sim_run_frame(it2sim_handle* sim, hal_frame* frame, it2sim_pose* pose)
{
    if (!sim || !frame) {
        return -1;
    }
    *frame = sim->inst->sim().frame();
    if (pose) {
        *pose = sim->inst->sim().pose();
    }
    return 0;
}

int it2sim_run_answer(it2sim_handle* sim, const hal_command* cmd)
{
    if (!sim || !cmd) {
        return -1;
    }
    Simulation& s = sim->inst->sim();
    const hal_frame& f = s.frame();
    if (f.done || cmd->seq != f.seq) {
        return -1;
    }
    s.answer(check_command(cmd->left_mps, cmd->right_mps, cmd->reward, cmd->seq,
                           &sim->refusals));
    return 0;
}

int it2sim_run_abort(it2sim_handle* sim)
{
    if (!sim || sim->inst->sim().over()) {
        return -1;
    }
    sim->inst->sim().abort();
    return 0;
}

int it2sim_run_write(const it2sim_handle* sim, const char* path)
{
    if (!sim) {
        return -1;
    }
    const std::string to = path ? path : sim->inst->options().out_path;
    if (to.empty()) {
        return 0;
    }
    try {
        return write_report(to, sim->inst->run_info(), sim->inst->sim().record()) ? 0 : -1;
    } catch (const std::exception&) {
        return -1;
    }
}

int it2sim_reset(it2sim_handle* sim, uint64_t seed, hal_frame* frame)
{
    if (!sim || !frame) {
        return -1;
    }
    sim->inst->sim().reset(seed);
    *frame = sim->inst->sim().frame();
    return 0;
}

int it2sim_step(it2sim_handle* sim, float left_mps, float right_mps, hal_frame* frame)
{
    if (!sim || !frame || !speed_ok(left_mps) || !speed_ok(right_mps)) {
        return -1;
    }
    Command cmd;
    cmd.left_mps = left_mps;
    cmd.right_mps = right_mps;
    if (!sim->inst->sim().step(cmd)) {
        return -1;
    }
    *frame = sim->inst->sim().frame();
    return 0;
}

int it2sim_get_pose(const it2sim_handle* sim, it2sim_pose* pose)
{
    if (!sim || !pose) {
        return -1;
    }
    *pose = sim->inst->sim().pose();
    return 0;
}

}  // extern "C"
