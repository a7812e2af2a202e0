// Frontier policy: the grid and its ray casts, the search on synthetic maps, and the policy's
// states closed around the kinematic fixture (alone and through explore_step()).
#include "tests.h"

#include "explore/explore_frontier.h"
#include "fixture.h"
#include "unit.h"

#define DIM EXPLORE_FRONTIER_DIM
#define MID (EXPLORE_FRONTIER_DIM / 2)

static int cell_at(int ix, int iy) {
  return iy * DIM + ix;
}

static explore_frontier_grid_t g_grid;
static explore_frontier_search_t g_search;

void test_frontier_grid(void) {
  explore_frontier_grid_t *g = &g_grid;
  // The start (1, 2) is the centre of cell (20, 20).
  explore_frontier_grid_reset(g, 1.0f, 2.0f, 0.5f);
  UT_EQ(explore_frontier_cell_of(g, 1.0f, 2.0f), cell_at(MID, MID));
  UT_EQ(explore_frontier_cell_of(g, 1.24f, 2.0f), cell_at(MID, MID));
  UT_EQ(explore_frontier_cell_of(g, 1.26f, 2.0f), cell_at(MID + 1, MID));
  UT_EQ(explore_frontier_cell_of(g, 1.0f, 1.74f), cell_at(MID, MID - 1));
  // Outside the 20 m x 20 m grid, and non-finite points.
  UT_EQ(explore_frontier_cell_of(g, 1.0f + 10.3f, 2.0f), EXPLORE_FRONTIER_NONE);
  UT_EQ(explore_frontier_cell_of(g, 1.0f, 2.0f - 10.3f), EXPLORE_FRONTIER_NONE);
  float zero = 0.0f;
  UT_EQ(explore_frontier_cell_of(g, zero / zero, 2.0f), EXPLORE_FRONTIER_NONE);
  UT_EQ(explore_frontier_cell_of(g, 1.0f, 1.0f / zero), EXPLORE_FRONTIER_NONE);
  UT_EQ(explore_frontier_cell_of(g, 1e30f, -1e30f), EXPLORE_FRONTIER_NONE);
  UT_EQ(explore_frontier_neighbour(cell_at(DIM - 1, 3), 0), EXPLORE_FRONTIER_NONE);
  UT_EQ(explore_frontier_neighbour(cell_at(0, 3), 2), EXPLORE_FRONTIER_NONE);
  UT_EQ(explore_frontier_neighbour(cell_at(4, 3), 1), cell_at(4, 4));
  UT_EQ(explore_frontier_neighbour(cell_at(4, 3), 3), cell_at(4, 2));
  UT_EQ(explore_frontier_neighbour(-5, 0), EXPLORE_FRONTIER_NONE);

  // A wall 1.25 m ahead (+x) on a cell boundary: free up to it, the cell behind it occupied.
  explore_frontier_cast(g, 1.0f, 2.0f, 0.0f, 1.25f, true);
  for (int k = 0; k <= 2; ++k) {
    UT_CHECK(explore_frontier_is_free(g, cell_at(MID + k, MID)));
    UT_CHECK(!explore_frontier_is_occupied(g, cell_at(MID + k, MID)));
  }
  UT_CHECK(!explore_frontier_is_free(g, cell_at(MID + 3, MID)));
  UT_CHECK(explore_frontier_is_occupied(g, cell_at(MID + 3, MID)));
  UT_CHECK(!explore_frontier_is_passable(g, cell_at(MID + 3, MID)));
  // A far reading (no hit) marks free space to 2.5 m only.
  explore_frontier_cast(g, 1.0f, 2.0f, 90.0f, 4.0f, false);
  UT_CHECK(explore_frontier_is_free(g, cell_at(MID, MID + 5)));
  UT_CHECK(!explore_frontier_is_free(g, cell_at(MID, MID + 6)));
  UT_CHECK(!explore_frontier_is_occupied(g, cell_at(MID, MID + 6)));
  // A later ray through an occupied cell clears it; a hit never marks a visited cell.
  explore_frontier_cast(g, 1.0f, 2.0f, 0.0f, 2.5f, true);
  UT_CHECK(!explore_frontier_is_occupied(g, cell_at(MID + 3, MID)));
  UT_CHECK(explore_frontier_is_free(g, cell_at(MID + 3, MID)));
  explore_frontier_mark_visited(g, cell_at(MID - 2, MID));
  explore_frontier_mark_visited(g, cell_at(MID - 2, MID));
  UT_EQ(g->visited, 1);
  explore_frontier_cast(g, 1.0f, 2.0f, 180.0f, 0.8f, true);
  UT_CHECK(!explore_frontier_is_occupied(g, cell_at(MID - 2, MID)));
  UT_CHECK(explore_frontier_is_passable(g, cell_at(MID - 2, MID)));
  UT_CHECK(!explore_frontier_is_target(g, cell_at(MID - 2, MID)));
  // A hit beyond 2 m is not trusted; bad arguments change nothing.
  explore_frontier_cast(g, 1.0f, 2.0f, -90.0f, 2.2f, true);
  UT_CHECK(!explore_frontier_is_occupied(g, cell_at(MID, MID - 5)));
  static uint32_t free_before[EXPLORE_FRONTIER_WORDS];
  static uint32_t occ_before[EXPLORE_FRONTIER_WORDS];
  for (int i = 0; i < EXPLORE_FRONTIER_WORDS; ++i) {
    free_before[i] = g->free_bits[i];
    occ_before[i] = g->occ_bits[i];
  }
  explore_frontier_cast(g, zero / zero, 2.0f, 0.0f, 1.0f, true);
  explore_frontier_cast(g, 1.0f, 2.0f, 1.0f / zero, 1.0f, true);
  explore_frontier_cast(g, 1.0f, 2.0f, 0.0f, -1.0f, true);
  explore_frontier_cast(g, 1.0f, 2.0f, 0.0f, zero / zero, true);
  UT_EQ_MEM(free_before, g->free_bits, sizeof free_before);
  UT_EQ_MEM(occ_before, g->occ_bits, sizeof occ_before);
  // Rays leaving the grid (its last cell spans x 10.25..10.75) stop at its edge.
  explore_frontier_cast(g, 10.4f, 2.0f, 0.0f, 2.0f, true);
  UT_CHECK(explore_frontier_is_free(g, cell_at(DIM - 1, MID)));
}

// A synthetic room: cells [x0, x1] x [y0, y1] free, everything else unknown.
static void free_box(explore_frontier_grid_t *g, int x0, int y0, int x1, int y1) {
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      explore_frontier_set_free(g, cell_at(ix, iy));
    }
  }
}

void test_frontier_search(void) {
  explore_frontier_grid_t *g = &g_grid;
  explore_frontier_search_t *w = &g_search;
  explore_frontier_grid_reset(g, 0.0f, 0.0f, 0.5f);
  // 6 x 4 free cells; the drone in (11, 11), one cell in from the left edge.
  free_box(g, 10, 10, 15, 13);
  explore_frontier_mark_visited(g, cell_at(11, 11));
  explore_frontier_plan_t pl = explore_frontier_search(g, w, cell_at(11, 11), 0);
  // Four neighbours at distance 1; (10, 11) and (11, 10) on the room's edges have the most
  // closed neighbours (the unknown cell beyond and the visited start): 2 against 1. Between the
  // two the preferred move decides, and without one the order of the search (-x before -y).
  UT_EQ(pl.dist, 1);
  UT_EQ(pl.target, cell_at(10, 11));
  UT_EQ(pl.move, 2);
  UT_CHECK(!pl.truncated);
  pl = explore_frontier_search(g, w, cell_at(11, 11), 3);
  UT_EQ(pl.target, cell_at(11, 10));
  UT_EQ(pl.move, 3);
  pl = explore_frontier_search(g, w, cell_at(11, 11), 2);
  UT_EQ(pl.target, cell_at(10, 11));
  // Among equally closed ones the preferred move wins: from (12, 11) with (11, 11) and (12, 10)
  // visited: (13, 11) and (12, 12) both have one closed neighbour; prefer +y.
  explore_frontier_mark_visited(g, cell_at(12, 11));
  explore_frontier_mark_visited(g, cell_at(12, 10));
  explore_frontier_mark_visited(g, cell_at(10, 11));
  pl = explore_frontier_search(g, w, cell_at(12, 11), 1);
  UT_EQ(pl.target, cell_at(12, 12));
  UT_EQ(pl.move, 1);
  pl = explore_frontier_search(g, w, cell_at(12, 11), 0);
  UT_EQ(pl.target, cell_at(13, 11));

  // A wall across the room (column 13 occupied except row 13): the nearest target on the far
  // side is reached through the gap, so the first move is +y, not +x.
  explore_frontier_grid_reset(g, 0.0f, 0.0f, 0.5f);
  free_box(g, 10, 10, 15, 13);
  for (int iy = 10; iy <= 12; ++iy) {
    explore_frontier_set_occupied(g, cell_at(13, iy), true);
  }
  for (int iy = 10; iy <= 13; ++iy) {
    for (int ix = 10; ix <= 12; ++ix) {
      explore_frontier_mark_visited(g, cell_at(ix, iy));
    }
  }
  pl = explore_frontier_search(g, w, cell_at(12, 10), 0);
  UT_EQ(pl.target, cell_at(13, 13));
  UT_EQ(pl.dist, 4);
  UT_EQ(pl.move, 1);
  // Blocked cells are not targets either; then the next one is beyond them.
  explore_frontier_block(g, cell_at(13, 13));
  pl = explore_frontier_search(g, w, cell_at(12, 10), 0);
  UT_EQ(pl.target, EXPLORE_FRONTIER_NONE);
  UT_EQ(pl.move, EXPLORE_FRONTIER_NONE);
  // No source in the grid: no plan.
  pl = explore_frontier_search(g, w, EXPLORE_FRONTIER_NONE, 0);
  UT_EQ(pl.target, EXPLORE_FRONTIER_NONE);

  // The whole grid free and the target in the far corner: the ring queue (two levels at most)
  // is never full and the search finds it 78 cells away.
  explore_frontier_grid_reset(g, 0.0f, 0.0f, 0.5f);
  free_box(g, 0, 0, DIM - 1, DIM - 1);
  for (int c = 0; c < EXPLORE_FRONTIER_CELLS - 1; ++c) {
    explore_frontier_mark_visited(g, c);
  }
  pl = explore_frontier_search(g, w, 0, 0);
  UT_EQ(pl.target, EXPLORE_FRONTIER_CELLS - 1);
  UT_EQ(pl.dist, 2 * (DIM - 1));
  UT_CHECK(!pl.truncated);
}

static explore_frontier_t g_pol;

static void pol_run(fixture_t *f, const explore_config_t *c, int steps) {
  for (int i = 0; i < steps; ++i) {
    explore_sense_t s;
    explore_cmd_t cmd;
    fx_sense(f, &s);
    explore_frontier_step(&g_pol, c, &s, &cmd);
    fx_move(f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
  }
}

// ALIGN -> GO -> WALL (outside the grid) -> GO (back in it).
void test_frontier_states(void) {
  explore_config_t c;
  explore_config_default(&c);
  static fixture_t f;
  fx_init(&f, 3.25f, 2.75f, 30.0f);
  fx_room(&f, 6.5f, 5.5f);
  explore_sense_t s;
  fx_sense(&f, &s);
  explore_frontier_reset(&g_pol, &c, &s);
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_ALIGN);
  UT_NEAR(g_pol.heading_deg, 0.0f, 1e-6f);
  UT_EQ(g_pol.grid.visited, 1);
  // Turns to 0 deg without moving, then flies.
  pol_run(&f, &c, 25);
  UT_NEAR(f.x, 3.25f, 1e-4f);
  UT_NEAR(f.y, 2.75f, 1e-4f);
  pol_run(&f, &c, 75);
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_GO);
  UT_NEAR(f.yaw_deg, 0.0f, 3.0f);
  pol_run(&f, &c, 50 * 20);
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_GO);
  UT_CHECK(g_pol.grid.visited > 15);
  UT_CHECK(f.min_clearance_m > c.frontier_stop_m - 0.05f);
  // An estimate 12 m away is outside the grid: wall-following.
  fx_init(&f, 3.25f, 2.75f, 0.0f);
  fx_room(&f, 6.5f, 5.5f);
  fx_sense(&f, &s);
  explore_frontier_reset(&g_pol, &c, &s);
  pol_run(&f, &c, 100);
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_GO);
  explore_cmd_t cmd;
  for (int i = 0; i < 2; ++i) {
    fx_sense(&f, &s);
    s.x += 12.0f;
    explore_frontier_step(&g_pol, &c, &s, &cmd);
  }
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_WALL);
  UT_EQ(g_pol.waypoint, EXPLORE_FRONTIER_NONE);
  UT_EQ(g_pol.wall.state, EXPLORE_WALL_SEEK);
  // Back in the grid: a search within 2 s finds a target and the walk goes on.
  pol_run(&f, &c, 50 * 2 + 5);
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_GO);
}

// A livelock is broken: a drone whose estimate flips between two cells, with one target 4 cells
// to the left of one and 4 to the right of the other, reverses its first move at every search;
// the fourth reversal without a new cell visited gives the target of that search up.
void test_frontier_livelock(void) {
  explore_config_t c;
  explore_config_default(&c);
  explore_sense_t s = {{4.0f, 4.0f, 4.0f, 4.0f}, 0u, 0.0f, 0.0f, 0.0f, 20u};
  explore_frontier_reset(&g_pol, &c, &s);
  // Row 20: cells 16..25 free, 17..24 visited; targets 16 and 25. No fresh ranges: no casts.
  for (int ix = 16; ix <= 25; ++ix) {
    explore_frontier_set_free(&g_pol.grid, cell_at(ix, MID));
    if (ix >= 17 && ix <= 24) {
      explore_frontier_mark_visited(&g_pol.grid, cell_at(ix, MID));
    }
  }
  explore_cmd_t cmd;
  explore_frontier_step(&g_pol, &c, &s, &cmd);
  UT_EQ(g_pol.state, EXPLORE_FRONTIER_GO);
  // Searches 2..4 reverse the first one's move (+x from cell 21, -x from cell 20, ...).
  for (int k = 1; k <= 4; ++k) {
    s.x = (k & 1) != 0 ? 0.5f : 0.0f;  // cells 21 and 20 in turn
    explore_frontier_step(&g_pol, &c, &s, &cmd);
    UT_EQ(g_pol.plan.move, (k & 1) != 0 ? 0 : 2);
    UT_EQ(g_pol.blocked, 0);
  }
  // The fourth reversal: the +x target (25) is given up and the search goes to 16.
  s.x = 0.5f;
  explore_frontier_step(&g_pol, &c, &s, &cmd);
  UT_EQ(g_pol.blocked, 1);
  UT_CHECK(explore_frontier_is_blocked(&g_pol.grid, cell_at(25, MID)));
  UT_EQ(g_pol.plan.target, cell_at(16, MID));
  UT_EQ(g_pol.plan.move, 2);
}

// A small room (8 x 5 cells) is covered within a minute; a 0.5 m box in the middle of it is
// mapped from its hits, never entered, and walked around.
void test_frontier_blocked(void) {
  explore_config_t c;
  explore_config_default(&c);
  static fixture_t f;
  fx_init(&f, 1.75f, 1.25f, 0.0f);
  fx_room(&f, 4.0f, 2.5f);
  explore_sense_t s;
  fx_sense(&f, &s);
  explore_frontier_reset(&g_pol, &c, &s);
  pol_run(&f, &c, 50 * 60);
  // The room is 8 x 5 cells; all of them are visited within a minute, without a contact.
  UT_CHECK(g_pol.passes >= 1u);
  // Each new pass holds the opposite heading (the camera looks the other way).
  UT_NEAR(g_pol.heading_deg, (g_pol.passes & 1u) != 0u ? 180.0f : 0.0f, 1e-6f);
  UT_CHECK(f.min_clearance_m > 0.2f);
  // Now a pillar box in the middle of a lane: hits mark it, and the walk goes around it.
  fx_init(&f, 0.75f, 1.25f, 0.0f);
  fx_room(&f, 4.0f, 2.5f);
  fx_add_wall(&f, 2.0f, 1.0f, 2.0f, 1.5f);
  fx_add_wall(&f, 2.0f, 1.5f, 2.5f, 1.5f);
  fx_add_wall(&f, 2.5f, 1.5f, 2.5f, 1.0f);
  fx_add_wall(&f, 2.5f, 1.0f, 2.0f, 1.0f);
  fx_sense(&f, &s);
  explore_frontier_reset(&g_pol, &c, &s);
  pol_run(&f, &c, 50 * 60);
  // The policy alone (no collision guard in this loop) passes the box at 0.15 m: no contact.
  UT_CHECK(f.min_clearance_m > 0.1f);
  int pillar = explore_frontier_cell_of(&g_pol.grid, 2.25f, 1.25f);
  UT_CHECK(!explore_frontier_is_visited(&g_pol.grid, pillar));
  UT_CHECK(!explore_frontier_is_passable(&g_pol.grid, pillar));
  ut_print("  frontier: pillar room ");
  ut_print_u64(g_pol.grid.visited);
  ut_print(" cells visited, ");
  ut_print_u64(g_pol.passes);
  ut_print(" passes, ");
  ut_print_u64(g_pol.blocked);
  ut_print(" given up, clearance ");
  ut_print_f(f.min_clearance_m, 2);
  ut_print(" m\n");
}

// Through explore_step(): 180 s in the paper's room at 0.5 and 1.0 m/s cover at least 95 % of
// its 143 cells, with the guard never needed.
void test_frontier_mission(void) {
  static explore_t ex;
  static fixture_t f;
  static const float speeds[2] = {0.5f, 1.0f};
  for (int k = 0; k < 2; ++k) {
    explore_config_t c;
    explore_config_default(&c);
    c.policy = EXPLORE_POLICY_FRONTIER;
    c.speed_mps = speeds[k];
    UT_EQ(explore_init(&ex, &c), SCOUT_OK);
    fx_init(&f, 0.75f, 2.75f, 0.0f);
    fx_room(&f, 6.5f, 5.5f);
    uint8_t cells[11][13] = {{0}};
    int visited = 0;
    explore_start(&ex);
    explore_output_t out;
    for (int i = 0; i < 50 * 190; ++i) {
      explore_input_t in;
      fx_input(&f, &in);
      out = explore_step(&ex, &in);
      fx_move(&f, out.vx, out.vy, out.yaw_rate_dps, out.motors_on ? out.z_m : 0.0f);
      int cx = (int)(f.x / 0.5f);
      int cy = (int)(f.y / 0.5f);
      if (out.mode == EXPLORE_MODE_EXPLORE && cx >= 0 && cx < 13 && cy >= 0 && cy < 11 &&
          !cells[cy][cx]) {
        cells[cy][cx] = 1;
        visited++;
      }
    }
    UT_EQ(out.mode, EXPLORE_MODE_LANDED);
    UT_CHECK(visited >= 136);
    UT_EQ(ex.counters.guard, 0);
    UT_CHECK(f.min_clearance_m > c.guard_distance_m);
    ut_print("  frontier ");
    ut_print_f(c.speed_mps, 1);
    ut_print(" m/s: coverage ");
    ut_print_u64((uint64_t)visited);
    ut_print("/143 clearance ");
    ut_print_f(f.min_clearance_m, 2);
    ut_print(" m passes ");
    ut_print_u64(ex.policy.frontier.passes);
    ut_print("\n");
  }
}
