/* The simulator answers at once and never drops or repeats a frame, so
 * none of hal/host's pairing, caching and drop rules has anything to do:
 * a read is the run's next frame, a write its answer. */
#include "hal_inproc.h"

#include "hal.h"
#include "it2_err.h"

static it2sim_handle *inproc_sim;

void hal_inproc_attach(it2sim_handle *sim)
{
    inproc_sim = sim;
}

int hal_init(void)
{
    return inproc_sim ? IT2_OK : IT2_E_INVAL;
}

void hal_deinit(void)
{
}

int hal_frame_read(struct hal_frame *frame, uint32_t timeout_ms)
{
    (void)timeout_ms; /* the frame is there: the simulator waits for us */
    return it2sim_run_frame(inproc_sim, frame, NULL) == 0 ? IT2_OK : IT2_E_IO;
}

int hal_command_write(const struct hal_command *cmd)
{
    return it2sim_run_answer(inproc_sim, cmd) == 0 ? IT2_OK : IT2_E_INVAL;
}

/* The robot moves only on an answer, so between answers it stands. */
void hal_motors_stop(void)
{
}
