"""What every tool and test shares: the robot's constants read from
hal/include/hal.h (robot), the one plain-Python geometry of maps, beams
and ranges (geometry), the LCM wire and URLs (lcmwire, lcm_url), result
naming (provenance), atomic writes (atomic), the algorithms' order,
labels and colours (algos), the checkout's paths and programs (paths).
Standard library only."""
