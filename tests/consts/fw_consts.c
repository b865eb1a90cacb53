/* The robot's constants as the firmware sees them: compiled like the
 * firmware (firmware/it2_config.h, hal/include/hal.h), printed one
 * `NAME value` a line for tests/consts/check_consts.py, which compares
 * them with hal.h's robot block as tools/it2lab/common/robot.py reads it.
 * Doubles with %.17g, floats in C99 %a hex: both read back exactly. */
#include <stdio.h>

#include "hal.h"
#include "it2_config.h"

static const float action_deg[] = IT2_ACTION_DEG;

int main(void)
{
    const struct hal_frame *f = NULL;
    const struct hal_command *c = NULL;

    printf("HAL_BEAMS %d\n", (int)HAL_BEAMS);
    printf("HAL_BEAMS_PER_SECTOR %d\n", (int)HAL_BEAMS_PER_SECTOR);
    printf("HAL_BEAM_FAN_DEG %.17g\n", (double)HAL_BEAM_FAN_DEG);
    printf("HAL_RANGE_MAX_M %.17g\n", (double)HAL_RANGE_MAX_M);
    printf("HAL_ROBOT_RADIUS_M %.17g\n", (double)HAL_ROBOT_RADIUS_M);
    printf("HAL_WHEEL_BASE_M %.17g\n", (double)HAL_WHEEL_BASE_M);
    printf("HAL_DT_S %.17g\n", (double)HAL_DT_S);
    printf("HAL_GOAL_RADIUS_M %.17g\n", (double)HAL_GOAL_RADIUS_M);
    printf("HAL_ACTIONS %d\n", (int)HAL_ACTIONS);
    /* what the controller computes with */
    printf("IT2_DT_S %a\n", (double)IT2_DT_S);
    printf("IT2_WHEEL_BASE_M %a\n", (double)IT2_WHEEL_BASE_M);
    printf("IT2_N_OUT %d\n", (int)IT2_N_OUT);
    printf("IT2_ACTION_DEG_COUNT %d\n", (int)(sizeof action_deg / sizeof action_deg[0]));
    /* the HAL's messages */
    printf("HAL_FRAME_RANGES %d\n", (int)(sizeof f->ranges_m / sizeof f->ranges_m[0]));
    printf("HAL_COMMAND_Q %d\n", (int)(sizeof c->q / sizeof c->q[0]));
    return 0;
}
