#include "robot/it2_drive.h"

#include "common/it2_math.h"

static const float it2_action_deg[IT2_N_OUT] = IT2_ACTION_DEG;

float it2_action_angle(unsigned a)
{
    return it2_action_deg[a] * IT2_DEG_TO_RAD;
}

float it2_speed(float d_min, float range_max)
{
    float d = d_min < range_max ? d_min : range_max;
    return IT2_BETA_MPS * d / range_max;
}

struct it2_wheels it2_drive(unsigned a, float d_min, float range_max)
{
    float v = it2_speed(d_min, range_max);
    float half_track_speed = 0.5f * IT2_WHEEL_BASE_M * it2_action_angle(a) / IT2_DT_S;
    struct it2_wheels w = { v - half_track_speed, v + half_track_speed };
    return w;
}

void it2_arc_end(float theta, float step_m, float *x, float *y)
{
    float half = 0.5f * theta, s, c;
    it2_sincosf(half, &s, &c);
    float chord = step_m * (half != 0.0f ? s / half : 1.0f);
    *x = chord * c;
    *y = chord * s;
}
