/// @file explore_frontier.h
/// Frontier policy (the fifth, not in the paper): a coverage walk over a coarse onboard grid.
///
/// The grid is EXPLORE_FRONTIER_DIM x EXPLORE_FRONTIER_DIM cells of cfg->frontier_cell_m
/// (40 x 40 of 0.5 m = 20 m x 20 m), aligned with the estimate's x / y axes and centred on the
/// cell the drone starts in. Four bit planes, fixed memory: *free* (a ToF ray went through),
/// *occupied* (a ToF hit lies in it; a later ray through it clears it), *blocked* (the policy
/// gave up reaching it; cleared with each new pass) and *visited* (the estimate has been in it).
/// Every step the four horizontal ranges are cast into it from the estimated pose. A bounded
/// breadth-first search (fixed ring queue, no recursion, no heap) from the drone's cell finds the
/// nearest free, unoccupied, unvisited cell; among the nearest ones it prefers the cell with the
/// most closed neighbours (so the walk eats the free space from its edges inward and leaves no
/// holes), then the one straight ahead. The drone holds a heading on a multiple of 90 deg and flies
/// holonomically (body-frame vx and vy, no yaw turns) toward the next cell of that path, so every
/// move is along one of the Multi-ranger's axes; the speed toward each sensor is limited by its
/// range (braking before the collision guard). A waypoint that a sensor shows blocked, or that is
/// not reached in time, is marked occupied. When no target is left the visited plane is cleared (a
/// new pass); with nothing reachable, or outside the grid, the policy wall-follows (explore_wall)
/// until a target appears.
///
///   ALIGN --heading within 3 deg--> GO --outside the grid / no target--> WALL
///   WALL --inside the grid and a target found (checked every 2 s)--> GO
///
/// The collision guard of explore_step() stays in front of it, as for every policy.
#ifndef EXPLORE_EXPLORE_FRONTIER_H
#define EXPLORE_EXPLORE_FRONTIER_H

#include "explore/explore_wall.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Cells per side of the grid.
#define EXPLORE_FRONTIER_DIM 40
/// Cells in the grid (1600).
#define EXPLORE_FRONTIER_CELLS (EXPLORE_FRONTIER_DIM * EXPLORE_FRONTIER_DIM)
/// 32-bit words of one bit plane.
#define EXPLORE_FRONTIER_WORDS ((EXPLORE_FRONTIER_CELLS + 31) / 32)
/// Ring queue of the search; a breadth-first search holds at most two distance levels, at most
/// 4 x EXPLORE_FRONTIER_DIM cells each in an open grid. A fuller queue truncates the search.
#define EXPLORE_FRONTIER_QUEUE 512
/// Moves of the grid (world frame): +x, +y, -x, -y.
#define EXPLORE_FRONTIER_MOVES 4
/// No move / no cell.
#define EXPLORE_FRONTIER_NONE (-1)

typedef enum explore_frontier_state {
  EXPLORE_FRONTIER_ALIGN = 0,  ///< turning to the grid heading
  EXPLORE_FRONTIER_GO = 1,     ///< flying toward the next cell of the path to a target
  EXPLORE_FRONTIER_WALL = 2,   ///< wall-following: outside the grid or nothing reachable left
} explore_frontier_state_t;

/// The onboard map.
typedef struct explore_frontier_grid {
  float x0, y0;  ///< world position of the lower-left corner of cell 0, m
  float cell_m;  ///< cell side, m
  uint32_t free_bits[EXPLORE_FRONTIER_WORDS];
  uint32_t occ_bits[EXPLORE_FRONTIER_WORDS];
  uint32_t blocked_bits[EXPLORE_FRONTIER_WORDS];
  uint32_t visited_bits[EXPLORE_FRONTIER_WORDS];
  uint16_t visited;  ///< cells with the visited bit
} explore_frontier_grid_t;

/// Scratch of one search (kept in the state: the stack budget is 512 B a step).
typedef struct explore_frontier_search_state {
  uint32_t seen_bits[EXPLORE_FRONTIER_WORDS];
  uint8_t first[EXPLORE_FRONTIER_CELLS / 4];  ///< first move of the path to each cell, 2 bits
  uint16_t queue[EXPLORE_FRONTIER_QUEUE];
} explore_frontier_search_t;

/// Result of a search.
typedef struct explore_frontier_plan {
  int16_t target;  ///< cell index of the chosen target, EXPLORE_FRONTIER_NONE when none
  int8_t move;     ///< first move from the source (0 +x, 1 +y, 2 -x, 3 -y), or NONE
  uint16_t dist;   ///< path length, cells
  bool truncated;  ///< the queue filled up (the search saw only part of the grid)
} explore_frontier_plan_t;

typedef struct explore_frontier {
  explore_frontier_state_t state;
  explore_frontier_grid_t grid;
  explore_frontier_search_t search;
  explore_frontier_plan_t plan;
  explore_wall_t wall;    ///< the fallback
  float heading_deg;      ///< held heading, a multiple of 90 deg
  int16_t cell;           ///< cell of the estimate, NONE outside the grid
  int16_t waypoint;       ///< cell the drone flies to, NONE when none
  uint32_t plan_ms;       ///< time since the last search
  uint32_t progress_ms;   ///< time since the waypoint was set or entered
  uint32_t blocked_ms;    ///< time the sensor toward the waypoint has shown it blocked
  uint32_t settle_ms;     ///< stop still to go before flying in a new direction
  uint32_t blocked;       ///< waypoints given up
  uint32_t passes;        ///< visited plane cleared because nothing was left
  uint16_t seen_visited;  ///< grid.visited when the reversals were last counted from 0
  uint8_t reversals;      ///< first-move reversals since (a livelock gives its target up)
  uint32_t turns;         ///< heading changes and fallback turns
} explore_frontier_t;

/// Empties the grid and centres it on (x, y) (the centre of cell (DIM/2, DIM/2)).
void explore_frontier_grid_reset(explore_frontier_grid_t *g, float x, float y, float cell_m);
/// Cell index of a world point, EXPLORE_FRONTIER_NONE outside the grid or for a non-finite point.
int explore_frontier_cell_of(const explore_frontier_grid_t *g, float x, float y);
/// Bits of a cell (false for an index outside the grid).
bool explore_frontier_is_free(const explore_frontier_grid_t *g, int cell);
bool explore_frontier_is_occupied(const explore_frontier_grid_t *g, int cell);
bool explore_frontier_is_blocked(const explore_frontier_grid_t *g, int cell);
bool explore_frontier_is_visited(const explore_frontier_grid_t *g, int cell);
/// Free or visited, and neither occupied nor blocked: the search may go through it.
bool explore_frontier_is_passable(const explore_frontier_grid_t *g, int cell);
/// Free, neither occupied nor blocked, not visited: a target.
bool explore_frontier_is_target(const explore_frontier_grid_t *g, int cell);
/// Neighbour of a cell after a move (0 +x, 1 +y, 2 -x, 3 -y); NONE off the grid.
int explore_frontier_neighbour(int cell, int move);
/// Sets the visited bit (counted once); ignores an index outside the grid.
void explore_frontier_mark_visited(explore_frontier_grid_t *g, int cell);
/// Sets or clears the occupied bit; ignores an index outside the grid.
void explore_frontier_set_occupied(explore_frontier_grid_t *g, int cell, bool occupied);
/// Marks a cell blocked (given up until the next pass); ignores an index outside the grid.
void explore_frontier_block(explore_frontier_grid_t *g, int cell);
/// Sets the free bit; ignores an index outside the grid.
void explore_frontier_set_free(explore_frontier_grid_t *g, int cell);
/// Casts one range from (x, y) along the world angle dir_deg: the cells it passes up to
/// range - 0.15 m (at most 2.5 m) become free and not occupied; with hit, the cell 0.1 m beyond
/// range (< 2 m only) becomes occupied unless visited. Non-finite arguments are ignored.
void explore_frontier_cast(explore_frontier_grid_t *g, float x, float y, float dir_deg,
                           float range_m, bool hit);
/// Breadth-first search from cell src through passable cells
/// for the nearest free, unoccupied, unvisited cell; ties go to the most closed neighbours, then
/// to a first move equal to prefer_move (0..3, or NONE).
explore_frontier_plan_t explore_frontier_search(const explore_frontier_grid_t *g,
                                                explore_frontier_search_t *w, int src,
                                                int prefer_move);

void explore_frontier_reset(explore_frontier_t *p, const explore_config_t *cfg,
                            const explore_sense_t *s);
void explore_frontier_step(explore_frontier_t *p, const explore_config_t *cfg,
                           const explore_sense_t *s, explore_cmd_t *cmd);

#ifdef __cplusplus
}
#endif
#endif
