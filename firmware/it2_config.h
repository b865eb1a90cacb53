/* it2nav compile-time configuration.
 *
 * Every size in the firmware comes from here. Each limit may be overridden
 * with -D on the compiler command line; the defaults follow
 * docs/model.md. Memory costs are for float32 on a Cortex-M4F.
 */
#ifndef IT2_CONFIG_H
#define IT2_CONFIG_H

#include "hal.h"

/* Network inputs: [s_left, s_front, s_right, s_goal]. Fixed by the state. */
#define IT2_N_IN 4

/* Network outputs, one Q value per action (+30, +15, 0, -15, -30 deg). */
#define IT2_N_OUT HAL_ACTIONS

/* Interval type-2 sets per input (the paper's K). */
#ifndef IT2_SETS
#define IT2_SETS 3
#endif

/* IT2FNN rule structure: IT2_RULES_GRID (one rule per combination of one
 * set of each input, IT2_SETS^4 rules) or IT2_RULES_DIAGONAL (rule j uses
 * set j of every input, IT2_SETS rules). Decided at compile time so the hot
 * path has no branch on it. */
#define IT2_RULES_GRID 0
#define IT2_RULES_DIAGONAL 1
#ifndef IT2_RULE_BASE
#define IT2_RULE_BASE IT2_RULES_GRID
#endif

#if IT2_RULE_BASE == IT2_RULES_GRID
#define IT2_RULES (IT2_SETS * IT2_SETS * IT2_SETS * IT2_SETS)
#else
#define IT2_RULES IT2_SETS
#endif

/* Type-1 FNN baseline: sets per input and its rule structure (same choices
 * as above). 6 sets on a grid = 1296 rules, 26 KiB of weights: host only. */
#ifndef FNN_SETS
#define FNN_SETS 6
#endif
#ifndef FNN_RULE_BASE
#define FNN_RULE_BASE IT2_RULES_GRID
#endif
#if FNN_RULE_BASE == IT2_RULES_GRID
#define FNN_RULES (FNN_SETS * FNN_SETS * FNN_SETS * FNN_SETS)
#else
#define FNN_RULES FNN_SETS
#endif

/* FNN-Q81, the type-1 control of the IT2FNN (--algo fnn-q81): FNN-Q's
 * network with the IT2FNN's sets per input (3: 81 rules), so that type-1
 * against type-2 is the only difference. It runs in FNN-Q's storage. */
#define FNN_Q81_SETS IT2_SETS
#if FNN_RULE_BASE == IT2_RULES_GRID
#define FNN_Q81_RULES (FNN_Q81_SETS * FNN_Q81_SETS * FNN_Q81_SETS * FNN_Q81_SETS)
#else
#define FNN_Q81_RULES FNN_Q81_SETS
#endif

/* BP-Q baseline: hidden tanh units of the 4-H-5 perceptron. */
#ifndef MLP_HIDDEN
#define MLP_HIDDEN 16
#endif

/* StreamQ(lambda) (--algo stream-q, docs/model.md, "StreamQ"): units in
 * each of its two hidden layers. 13 is the most for which StreamQ (its
 * weights, traces and update's working memory) fits in the static storage
 * of IT2FNN-Q, which it shares, so that the MCU image carries both
 * within its 4 KiB of static RAM. */
#ifndef IT2_STREAMQ_HIDDEN
#define IT2_STREAMQ_HIDDEN 13
#endif

/* Type reducer of the IT2FNN's layer 4 (enum km_algo of km/km.h):
 * KM_ALGO_KM, KM_ALGO_EKM or KM_ALGO_EIASC; all give the same interval,
 * EIASC fastest (docs/km.md). */
#ifndef IT2_TYPE_REDUCER
#define IT2_TYPE_REDUCER KM_ALGO_EIASC
#endif

/* Largest rule count the type-reduction code accepts. Costs nothing by
 * itself: callers own the work buffers. Must be >= IT2_RULES and fit the
 * uint16_t sort order. */
#ifndef KM_MAX_RULES
#define KM_MAX_RULES 1024
#endif

/* Iteration bound of KM and EKM. After their first step every step that
 * does not stop lowers the switch point, so n rules take at most n + 2
 * steps (docs/km.md); a bound of KM_MAX_RULES + 2 is never a working
 * limit, only a guard against a broken invariant. Random cases stop
 * within 16; adversarial ones of a few hundred rules need over 128. */
#ifndef KM_MAX_ITER
#define KM_MAX_ITER (KM_MAX_RULES + 2)
#endif

/* 1: km_interval has KM and EKM besides EIASC. 0: EIASC alone, the other
 * two refused as IT2_E_INVAL: the MCU images are built so (2.7 KB less
 * text), as their network runs IT2_TYPE_REDUCER, EIASC, only. */
#ifndef KM_WITH_ITERATIVE
#define KM_WITH_ITERATIVE 1
#endif

/* 1: km_interval's EIASC takes the network's specialised walks, and
 * every copy of the walks finishes its result inline: the host's speed
 * on few rules. 0: km_interval's EIASC runs the one generic copy of the
 * walks, and the copies share one finish: the MCU images are built so
 * (mk/mcu.mk), their flash being full. The same bits either way. */
#ifndef IT2_KM_SPECIALISED
#define IT2_KM_SPECIALISED 1
#endif

/* The robot's geometry, beams and control period are hal.h's (HAL_*),
 * shared with the simulator and the tools; the sensor range D comes with
 * every frame. The controller's own constants: */
#define IT2_BETA_MPS 2.0f          /* speed scale beta of v = beta min(d_min, D) / D */
#define IT2_DT_S ((float)HAL_DT_S) /* control period, seconds */
#define IT2_WHEEL_BASE_M ((float)HAL_WHEEL_BASE_M) /* differential drive track, metres */
/* heading change per step, left positive, from the sharpest left turn to
 * the sharpest right one (the shield and the detour layer count on that
 * order) */
#define IT2_ACTION_DEG {30.0f, 15.0f, 0.0f, -15.0f, -30.0f}
#define IT2_ACT_SHARP_LEFT 0u
#define IT2_ACT_SHARP_RIGHT (IT2_N_OUT - 1u)

/* Initial sets from expertise (docs/model.md, "Initial sets from
 * expertise"), in normalised input units, {m1, m2, sigma} each: distance /
 * D danger, moderate, safe; goal angle / pi negative, zero, positive.
 * Overridable for experiments. */
#ifndef IT2_SETS_DISTANCE
#define IT2_SETS_DISTANCE \
    {{0.00f, 0.08f, 0.12f}, {0.30f, 0.40f, 0.15f}, {0.85f, 1.00f, 0.20f}}
#endif
#ifndef IT2_SETS_GOAL
#define IT2_SETS_GOAL \
    {{-0.55f, -0.45f, 0.25f}, {-0.05f, 0.05f, 0.20f}, {0.45f, 0.55f, 0.25f}}
#endif

/* Learning defaults (paper: gamma 0.9, the greedy action with probability
 * 0.85, so exploration epsilon = 0.15). */
#define IT2_GAMMA 0.9f
#define IT2_EPSILON 0.15f
/* Learning-rate schedule (ours, docs/model.md, "Learning-rate schedule"):
 * after k learning episodes every rate is the paper's times
 * 1 / (1 + k / IT2_RATE_DECAY_EPISODES); 0 keeps the paper's rates. */
#ifndef IT2_RATE_DECAY_EPISODES
#define IT2_RATE_DECAY_EPISODES 10.0f
#endif

/* Reward defaults (docs/model.md, "Reward": 0.3, 0.3, 1 scaled by 0.3),
 * except d_safe: 0.5 m, not the starting spec's 1 m (docs/model.md, "Why
 * d_safe is 0.5 m"). The collision penalty is the goal reward unless set
 * apart. */
#define IT2_K_GOAL 0.09f
#define IT2_K_OBS 0.09f
#define IT2_R_END 0.3f
#define IT2_R_COLLISION 0.3f
#define IT2_D_SAFE_M 0.5f
/* 1: the approach term counts progress per metre the speed law allowed
 * (ours, docs/model.md, "Reward"); 0: per beta dt metres (the spec). */
#ifndef IT2_REWARD_PER_METRE
#define IT2_REWARD_PER_METRE 0
#endif

/* Boundary following for detours (firmware/nav/it2_detour.h; ours, on by
 * default in greedy runs: it takes over only while the robot's disc cannot
 * go straight at the goal and the policy has stalled, so an open map's
 * policy is left alone; 100 steps: a policy rounding an obstacle on an open
 * map gains on the goal well within them): steps without progress before
 * following (0: off), the progress that counts, the range kept from the
 * boundary and the range that counts as hitting it (both from the robot's
 * centre). */
#ifndef IT2_DETOUR_STALL_STEPS
#define IT2_DETOUR_STALL_STEPS 100u
#endif
#define IT2_DETOUR_PROGRESS_M 0.1f
#define IT2_DETOUR_FOLLOW_M 0.7f
#define IT2_DETOUR_HIT_M 0.3f
/* A gap the detour layer takes must leave this clearance each side of the
 * robot: the shield's margin, so the shield lets it through. */
#define IT2_DETOUR_GAP_CLEAR_M 0.1f

/* Safety shield (firmware/nav/it2_shield.h; ours): the clearance, metres,
 * the next move must keep from every obstacle point the beams see; 0: off.
 * On at 0.1 m: the paper's results still hold with it, and it ends nearly
 * every collision (docs/model.md, "Why the safety shield is on"). */
#ifndef IT2_SHIELD_MARGIN_M
#define IT2_SHIELD_MARGIN_M 0.1f
#endif

/* Host builds carry the baselines; the MCU image sets this to 0 and
 * carries IT2FNN-Q alone (FNN-Q's 1296 rules need 26 KiB of weights). */
#ifndef IT2_WITH_BASELINES
#define IT2_WITH_BASELINES 1
#endif

/* Policy selection (app/it2_select.h) keeps a second copy of the
 * parameters. The MCU image sets this to 0 and leaves it out: the copy
 * (1.7 KiB for IT2FNN-Q) would take its static RAM past the 4 KiB budget
 * (make size); there, a run asking for --select-best is refused. */
#ifndef IT2_WITH_SELECT
#define IT2_WITH_SELECT 1
#endif

/* The options' names, config keys and one-line usage texts
 * (app/it2_options.c) are for a command line and a result's config. The
 * MCU image, which has neither and reads its options by wire position,
 * sets this to 0 and keeps empty strings instead (about 2 KiB of flash). */
#ifndef IT2_WITH_OPTION_TEXT
#define IT2_WITH_OPTION_TEXT 1
#endif

#if IT2_RULES > KM_MAX_RULES
#error "IT2_RULES exceeds KM_MAX_RULES"
#endif
#if KM_MAX_RULES > 65535
#error "KM_MAX_RULES must fit uint16_t"
#endif
#if IT2_SETS < 1 || FNN_SETS < 1
#error "need at least one set per input"
#endif
#if FNN_Q81_SETS > FNN_SETS
#error "FNN-Q81 runs in FNN-Q's storage: FNN_SETS must be at least IT2_SETS"
#endif

#endif /* IT2_CONFIG_H */
