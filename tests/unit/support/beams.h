/* The beams' directions as hal.h defines them, for tests that build scans
 * of a made-up world. */
#ifndef TEST_BEAMS_H
#define TEST_BEAMS_H

/* Direction of beam i (0 = rightmost) in radians from the heading, left
 * positive: evenly over HAL_BEAM_FAN_DEG, centred on the heading. */
double beam_angle_rad(int i);

#endif /* TEST_BEAMS_H */
