#include "beams.h"

#include "hal.h"

double beam_angle_rad(int i)
{
    const double pi = 3.14159265358979323846;
    double fan = HAL_BEAM_FAN_DEG;
    return (-0.5 * fan + i * fan / (HAL_BEAMS - 1)) * pi / 180.0;
}
