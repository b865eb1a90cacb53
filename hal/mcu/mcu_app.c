/* The firmware image's application (mcu_app.h). */
#include "mcu_app.h"

#include <stddef.h>
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_setup.h"
#include "board.h"
#include "common/it2_crc32.h"
#include "hal.h"
#include "hal_mcu.h"
#include "it2_err.h"

#define MCU_RESUME_MAGIC 0x4E555249u /* "IRUN" */

/* The only state the loop keeps between frames, besides the network in
 * it2_models.c's static storage; the run's settings are in the resume
 * record, not on the control loop's stack. */
static struct it2_app app;
static BOARD_NOINIT struct mcu_resume resume;

struct mcu_resume *mcu_app_resume(void)
{
    return &resume;
}

const struct it2_app *mcu_app_state(void)
{
    return &app;
}

static uint32_t resume_crc(void)
{
    return it2_crc32(0u, &resume, offsetof(struct mcu_resume, crc));
}

static void resume_seal(void)
{
    resume.crc = resume_crc();
}

/* Bind the network, agent and loop from the run's settings exactly as
 * the host does (it2_app_setup); the temporaries stay in this frame, gone
 * before the first control step. */
static __attribute__((noinline)) int setup(void)
{
    return it2_app_setup(&app, &resume.cfg.run);
}

/* The blob is streamed between the network's parameters and the flash
 * (it2_blob_save/load): this is scratch for its header, trailer and the
 * pieces its CRC is checked on, not a copy of it. Out of line, so the
 * control loop's frame does not carry it. */
#define PARAMS_SCRATCH 64u

static __attribute__((noinline)) int params_io(int save)
{
    uint8_t scratch[PARAMS_SCRATCH];
    return save ? it2_app_save(&app, scratch, sizeof scratch)
                : it2_app_load(&app, scratch, sizeof scratch);
}

/* A checkpoint: the copy a reset resumes from. */
static int checkpoint(void)
{
    int err = params_io(1);
    if (err == IT2_OK) {
        resume.saved = 1u;
        resume.resets = 0u;
        resume_seal();
    } else {
        hal_log("cannot store the parameters (the copy before stays)", err);
    }
    return err;
}

/* it2_app_run's loop, but a lost peer idles instead of ending the run,
 * the watchdog is kicked per frame, and (MCU_CFG_SAVE) an episode that
 * learned is checkpointed once its last command is out. */
static __attribute__((noinline)) int mcu_app_run(void)
{
    struct hal_frame frame;
    struct hal_command cmd;
    uint32_t stored = app.agent.updates;
    int lost = 0;

    for (;;) {
        int err = hal_frame_read(&frame, app.cfg.frame_timeout_ms);
        if (err == IT2_E_CORRUPT) {
            continue; /* dropped and counted by the binding */
        }
        if (err == IT2_E_TIMEOUT) {
            /* The binding has stopped the motors, and does at every timeout. */
            if (!lost) {
                hal_log("no frame from the bridge: motors stopped until frames return", err);
            }
            lost = 1;
            continue;
        }
        if (err < 0) {
            hal_motors_stop();
            hal_log("cannot read frames: motors stopped", err);
            return err;
        }
        if (lost) {
            hal_log("frames again: the run goes on at seq", frame.seq);
            lost = 0;
        }
        if (frame.done) {
            hal_motors_stop();
            return IT2_OK;
        }
        if (it2_app_step(&app, &frame, &cmd) == IT2_E_RANGE) {
            hal_log("bad sensor frame (NaN, infinite or negative value): motors stopped; seq",
                    frame.seq);
        }
        err = hal_command_write(&cmd);
        if (err < 0) {
            hal_motors_stop();
            hal_log("cannot send the motor command: motors stopped", err);
            return err;
        }
        board_watchdog_kick();
        if ((resume.cfg.flags & MCU_CFG_SAVE) && app.agent.updates != stored &&
            (frame.collision || frame.goal_reached || frame.timeout)) {
            checkpoint();
            stored = app.agent.updates;
        }
    }
}

/* A run to resume: the record is whole, the reset kept RAM, and resets
 * have not come back again and again with no checkpoint between. */
static int resumable(void)
{
    return board_reset_cause() != BOARD_RESET_POWER && resume.magic == MCU_RESUME_MAGIC &&
           resume.crc == resume_crc() && resume.resets < MCU_RESUME_MAX;
}

/* The end of the run: the last save's result (or the load's) in params.
 * Out of line, so the report is not on the stack under the loop. */
static __attribute__((noinline)) void report(int err, int params)
{
    struct mcu_bye bye;
    memset(&bye, 0, sizeof bye);
    bye.params = params;
    bye.updates = app.agent.updates;
    bye.refused = app.agent.refused;
    bye.result = err;
    hal_mcu_stats(&bye);
    hal_mcu_bye(&bye);
}

int mcu_app_main(void)
{
    int err, params = IT2_OK, configured = 0;

    hal_init();
    board_watchdog_start(MCU_WATCHDOG_MS);
    if (resumable()) {
        int loaded = IT2_E_NODATA; /* the run has none stored: its seed's weights */
        hal_motors_stop();
        resume.resets++;
        resume_seal();
        err = setup();
        if (err == IT2_OK && (resume.saved || (resume.cfg.flags & MCU_CFG_LOAD))) {
            loaded = params = params_io(0);
        }
        hal_log(board_reset_cause() == BOARD_RESET_WATCHDOG
                    ? "reset by the watchdog: run resumed; parameters load result"
                    : "reset: run resumed; parameters load result",
                loaded);
    } else {
        resume.magic = 0u; /* nothing to resume until this run is set up */
        while ((err = hal_mcu_config_read(&resume.cfg, 0u)) < 0 || (err = setup()) < 0) {
            hal_log("config refused (a setting out of range, or not it2fnn-q)", err);
        }
        resume.magic = MCU_RESUME_MAGIC;
        resume.resets = 0u;
        resume.saved = 0u;
        resume_seal();
        if (resume.cfg.flags & MCU_CFG_LOAD) {
            params = params_io(0);
        }
        configured = 1;
    }
    if (err == IT2_OK && (resume.cfg.flags & MCU_CFG_LOAD) && params < 0) {
        /* Told to run given parameters (a deployed policy): never on others. */
        hal_motors_stop();
        hal_log("parameters not loaded: run refused, motors stopped", params);
        err = params;
    }
    if (configured) {
        hal_mcu_ready(err, params);
    }
    if (err == IT2_OK) {
        err = mcu_app_run();
    }
    if (err == IT2_OK && (resume.cfg.flags & MCU_CFG_SAVE)) {
        params = checkpoint();
    }
    resume.magic = 0u; /* the run is over: a reset from here on starts afresh */
    report(err, params);
    hal_deinit();
    return err < 0 ? 1 : 0;
}
