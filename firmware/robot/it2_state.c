#include "robot/it2_state.h"

#include "common/it2_math.h"
#include "it2_err.h"

static float it2_sector_min(const float *ranges, float range_max)
{
    float m = range_max;
    for (unsigned i = 0; i < HAL_BEAMS_PER_SECTOR; i++) {
        if (ranges[i] < m) {
            m = ranges[i];
        }
    }
    return m;
}

/* Wrap into (-pi, pi] so that a bearing just past -pi reads as left. */
static float it2_wrap_angle(float a)
{
    while (a > IT2_PI) {
        a -= 2.0f * IT2_PI;
    }
    while (a <= -IT2_PI) {
        a += 2.0f * IT2_PI;
    }
    return a;
}

/* Every check on every reading, so that the flags name each kind of
 * fault a frame has, not only the first. */
static unsigned it2_scan_flags(const float ranges[HAL_BEAMS], float range_max,
                               float goal_angle)
{
    unsigned flags = 0u;
    if (!it2_isfinite(range_max) || range_max <= 0.0f) {
        flags |= IT2_SCAN_BAD_D;
    }
    for (unsigned i = 0; i < HAL_BEAMS; i++) {
        if (!it2_isfinite(ranges[i]) || ranges[i] < 0.0f) {
            flags |= IT2_SCAN_BAD_RANGE;
        } else if (ranges[i] > range_max) {
            flags |= IT2_SCAN_CLAMPED;
        }
    }
    if (!it2_isfinite(goal_angle) || goal_angle > IT2_STATE_ANGLE_MAX_RAD ||
        goal_angle < -IT2_STATE_ANGLE_MAX_RAD) {
        flags |= IT2_SCAN_BAD_ANGLE;
    } else if (goal_angle > IT2_PI || goal_angle <= -IT2_PI) {
        flags |= IT2_SCAN_WRAPPED;
    }
    return flags;
}

int it2_state_read(const float ranges[HAL_BEAMS], float range_max,
                   float goal_angle, float x[IT2_N_IN], unsigned *flags)
{
    *flags = it2_scan_flags(ranges, range_max, goal_angle);
    if (*flags & IT2_SCAN_BAD) {
        return IT2_E_RANGE;
    }
    x[0] = it2_sector_min(ranges + 2 * HAL_BEAMS_PER_SECTOR, range_max) / range_max;
    x[1] = it2_sector_min(ranges + HAL_BEAMS_PER_SECTOR, range_max) / range_max;
    x[2] = it2_sector_min(ranges, range_max) / range_max;
    x[3] = it2_wrap_angle(goal_angle) / IT2_PI;
    return IT2_OK;
}

int it2_state_from_scan(const float ranges[HAL_BEAMS], float range_max,
                        float goal_angle, float x[IT2_N_IN])
{
    unsigned flags;
    return it2_state_read(ranges, range_max, goal_angle, x, &flags);
}

float it2_scan_min(const float ranges[HAL_BEAMS], float range_max)
{
    float m = range_max;
    for (unsigned i = 0; i < HAL_BEAMS; i++) {
        if (ranges[i] < m) {
            m = ranges[i];
        }
    }
    return m;
}
