#include "explore/explore_frontier.h"

#include "explore/explore_math.h"
#include "scout/angle.h"

// Rays mark free space up to this short of the reading (the noise of a 2.5 m reading is about
// 4 cm), and never farther than FREE_MAX_M (a far reading is 4 m, and long ones are noisier).
#define FREE_MARGIN_M 0.15f
#define FREE_MAX_M 2.5f
// A hit marks the cell HIT_BEYOND_M behind the surface, so that a wall on a cell boundary marks
// the cell behind it, not the one in front; hits are used up to HIT_MAX_M only.
#define HIT_BEYOND_M 0.1f
#define HIT_MAX_M 2.0f
// Search again at least this often (ms), and from the wall fallback this often.
#define REPLAN_MS 1000u
#define RETRY_MS 2000u
// Heading hold: rate = gain * error; no translation while the error is above GATE_DEG.
#define YAW_GAIN 3.0f
#define YAW_GATE_DEG 10.0f
#define ALIGN_DONE_DEG 3.0f
// Stop before a change of direction for this long per m/s of speed (the simulated drone, 0.15 s
// lag and 3 m/s^2, stops from 1 m/s in about 0.4 s).
#define SETTLE_MS_PER_MPS 400.0f
// Reversals of the first move without a new cell visited before the target is given up.
#define REVERSALS_MAX 4u
// Speed toward a sensor whose reading is not fresh.
#define BLIND_SPEED_MPS 0.1f

static const int k_dx[EXPLORE_FRONTIER_MOVES] = {1, 0, -1, 0};
static const int k_dy[EXPLORE_FRONTIER_MOVES] = {0, 1, 0, -1};

static bool bit_get(const uint32_t *b, int i) {
  return ((b[(unsigned)i >> 5] >> ((unsigned)i & 31u)) & 1u) != 0u;
}

static void bit_put(uint32_t *b, int i, bool on) {
  uint32_t m = 1u << ((unsigned)i & 31u);
  b[(unsigned)i >> 5] = on ? (b[(unsigned)i >> 5] | m) : (b[(unsigned)i >> 5] & ~m);
}

static bool in_grid(int cell) {
  return cell >= 0 && cell < EXPLORE_FRONTIER_CELLS;
}

static void clear_plane(uint32_t *b) {
  for (int i = 0; i < EXPLORE_FRONTIER_WORDS; ++i) {
    b[i] = 0u;
  }
}

void explore_frontier_grid_reset(explore_frontier_grid_t *g, float x, float y, float cell_m) {
  g->cell_m = cell_m;
  float half = ((float)(EXPLORE_FRONTIER_DIM / 2) + 0.5f) * cell_m;
  g->x0 = x - half;
  g->y0 = y - half;
  clear_plane(g->free_bits);
  clear_plane(g->occ_bits);
  clear_plane(g->blocked_bits);
  clear_plane(g->visited_bits);
  g->visited = 0;
}

int explore_frontier_cell_of(const explore_frontier_grid_t *g, float x, float y) {
  float fx = (x - g->x0) / g->cell_m;
  float fy = (y - g->y0) / g->cell_m;
  const float dim = (float)EXPLORE_FRONTIER_DIM;
  // Written so that NaN fails: no float-to-int conversion of an out-of-range value.
  if (!(fx >= 0.0f && fx < dim && fy >= 0.0f && fy < dim)) {
    return EXPLORE_FRONTIER_NONE;
  }
  int ix = (int)fx;
  int iy = (int)fy;
  if (ix >= EXPLORE_FRONTIER_DIM || iy >= EXPLORE_FRONTIER_DIM) {
    return EXPLORE_FRONTIER_NONE;
  }
  return iy * EXPLORE_FRONTIER_DIM + ix;
}

bool explore_frontier_is_free(const explore_frontier_grid_t *g, int cell) {
  return in_grid(cell) && bit_get(g->free_bits, cell);
}

bool explore_frontier_is_occupied(const explore_frontier_grid_t *g, int cell) {
  return in_grid(cell) && bit_get(g->occ_bits, cell);
}

bool explore_frontier_is_blocked(const explore_frontier_grid_t *g, int cell) {
  return in_grid(cell) && bit_get(g->blocked_bits, cell);
}

bool explore_frontier_is_visited(const explore_frontier_grid_t *g, int cell) {
  return in_grid(cell) && bit_get(g->visited_bits, cell);
}

bool explore_frontier_is_passable(const explore_frontier_grid_t *g, int cell) {
  return in_grid(cell) && !bit_get(g->occ_bits, cell) && !bit_get(g->blocked_bits, cell) &&
         (bit_get(g->free_bits, cell) || bit_get(g->visited_bits, cell));
}

bool explore_frontier_is_target(const explore_frontier_grid_t *g, int cell) {
  return explore_frontier_is_passable(g, cell) && !bit_get(g->visited_bits, cell);
}

int explore_frontier_neighbour(int cell, int move) {
  if (!in_grid(cell) || move < 0 || move >= EXPLORE_FRONTIER_MOVES) {
    return EXPLORE_FRONTIER_NONE;
  }
  int ix = cell % EXPLORE_FRONTIER_DIM + k_dx[move];
  int iy = cell / EXPLORE_FRONTIER_DIM + k_dy[move];
  if (ix < 0 || ix >= EXPLORE_FRONTIER_DIM || iy < 0 || iy >= EXPLORE_FRONTIER_DIM) {
    return EXPLORE_FRONTIER_NONE;
  }
  return iy * EXPLORE_FRONTIER_DIM + ix;
}

void explore_frontier_mark_visited(explore_frontier_grid_t *g, int cell) {
  if (in_grid(cell) && !bit_get(g->visited_bits, cell)) {
    bit_put(g->visited_bits, cell, true);
    g->visited++;
  }
}

void explore_frontier_set_occupied(explore_frontier_grid_t *g, int cell, bool occupied) {
  if (in_grid(cell)) {
    bit_put(g->occ_bits, cell, occupied);
  }
}

void explore_frontier_block(explore_frontier_grid_t *g, int cell) {
  if (in_grid(cell)) {
    bit_put(g->blocked_bits, cell, true);
  }
}

void explore_frontier_set_free(explore_frontier_grid_t *g, int cell) {
  if (in_grid(cell)) {
    bit_put(g->free_bits, cell, true);
  }
}

// A ray through a cell is evidence that it is free, newer than an earlier hit in it.
static void mark_free(explore_frontier_grid_t *g, float x, float y) {
  int cell = explore_frontier_cell_of(g, x, y);
  if (cell != EXPLORE_FRONTIER_NONE) {
    bit_put(g->free_bits, cell, true);
    bit_put(g->occ_bits, cell, false);
  }
}

void explore_frontier_cast(explore_frontier_grid_t *g, float x, float y, float dir_deg,
                           float range_m, bool hit) {
  if (!angle_isfinite(x) || !angle_isfinite(y) || !explore_in_rangef(dir_deg, -720.0f, 720.0f) ||
      !explore_in_rangef(range_m, 0.0f, 100.0f)) {
    return;
  }
  float c = angle_cos_deg(dir_deg);
  float s = angle_sin_deg(dir_deg);
  float free_to = explore_minf(range_m - FREE_MARGIN_M, FREE_MAX_M);
  // Half-cell samples: at most 2 * 2.5 / 0.2 + 1 = 26 for the smallest cell.
  float step = 0.5f * g->cell_m;
  for (float d = 0.0f; d < free_to; d += step) {
    mark_free(g, x + d * c, y + d * s);
  }
  if (free_to > 0.0f) {
    mark_free(g, x + free_to * c, y + free_to * s);
  }
  if (hit && range_m < HIT_MAX_M) {
    float d = range_m + HIT_BEYOND_M;
    int cell = explore_frontier_cell_of(g, x + d * c, y + d * s);
    // A cell the drone has been in is not a wall, whatever a reading says.
    if (cell != EXPLORE_FRONTIER_NONE && !bit_get(g->visited_bits, cell)) {
      bit_put(g->occ_bits, cell, true);
    }
  }
}

// --- Search ---

static int first_get(const explore_frontier_search_t *w, int cell) {
  return (w->first[(unsigned)cell >> 2] >> (((unsigned)cell & 3u) * 2u)) & 3;
}

static void first_put(explore_frontier_search_t *w, int cell, int move) {
  unsigned sh = ((unsigned)cell & 3u) * 2u;
  uint8_t *b = &w->first[(unsigned)cell >> 2];
  *b = (uint8_t)((*b & ~(3u << sh)) | ((unsigned)move << sh));
}

// One search: the queue as a ring, the distance level being expanded, the best target so far.
typedef struct search_ctx {
  const explore_frontier_grid_t *g;
  explore_frontier_search_t *w;
  int src;
  int prefer;
  unsigned head, count;  // ring queue
  unsigned level_left;   // entries of the current distance level still queued
  unsigned next_level;   // entries of the next level queued so far
  int best_score;        // -1 until a target is found
  explore_frontier_plan_t plan;
} search_ctx_t;

static void search_push(search_ctx_t *x, int cell, int move) {
  if (x->count >= EXPLORE_FRONTIER_QUEUE) {
    x->plan.truncated = true;
    return;
  }
  bit_put(x->w->seen_bits, cell, true);
  first_put(x->w, cell, move);
  x->w->queue[(x->head + x->count) % EXPLORE_FRONTIER_QUEUE] = (uint16_t)cell;
  x->count++;
  x->next_level++;
}

// Closed neighbours: off the grid, not passable (walls, unknown space) or already visited.
static int closed_neighbours(const explore_frontier_grid_t *g, int cell) {
  int n = 0;
  for (int m = 0; m < EXPLORE_FRONTIER_MOVES; ++m) {
    int nb = explore_frontier_neighbour(cell, m);
    if (!explore_frontier_is_passable(g, nb) || explore_frontier_is_visited(g, nb)) {
      n++;
    }
  }
  return n;
}

static void search_consider(search_ctx_t *x, int cell, uint16_t dist) {
  int move = first_get(x->w, cell);
  int score = 2 * closed_neighbours(x->g, cell) + (move == x->prefer ? 1 : 0);
  if (score > x->best_score) {
    x->best_score = score;
    x->plan.target = (int16_t)cell;
    x->plan.move = (int8_t)move;
    x->plan.dist = dist;
  }
}

static void search_expand(search_ctx_t *x, int cell) {
  for (int m = 0; m < EXPLORE_FRONTIER_MOVES; ++m) {
    int nb = explore_frontier_neighbour(cell, m);
    if (nb == EXPLORE_FRONTIER_NONE || bit_get(x->w->seen_bits, nb) ||
        !explore_frontier_is_passable(x->g, nb)) {
      continue;
    }
    search_push(x, nb, cell == x->src ? m : first_get(x->w, cell));
  }
}

explore_frontier_plan_t explore_frontier_search(const explore_frontier_grid_t *g,
                                                explore_frontier_search_t *w, int src,
                                                int prefer_move) {
  search_ctx_t x = {g, w, src, prefer_move, 0u, 0u, 1u, 0u, -1, {0, 0, 0, false}};
  x.plan.target = EXPLORE_FRONTIER_NONE;
  x.plan.move = EXPLORE_FRONTIER_NONE;
  if (!in_grid(src)) {
    return x.plan;
  }
  clear_plane(w->seen_bits);
  search_push(&x, src, 0);
  x.next_level = 0;
  uint16_t dist = 0;
  while (x.count > 0u) {
    int cell = w->queue[x.head];
    x.head = (x.head + 1u) % EXPLORE_FRONTIER_QUEUE;
    x.count--;
    x.level_left--;
    if (cell != src && explore_frontier_is_target(g, cell)) {
      search_consider(&x, cell, dist);
    } else if (x.best_score < 0) {
      // Once a target is known only its level is finished; nothing farther can win.
      search_expand(&x, cell);
    }
    if (x.level_left == 0u) {
      if (x.best_score >= 0) {
        break;
      }
      dist++;
      x.level_left = x.next_level;
      x.next_level = 0;
    }
  }
  return x.plan;
}

// --- Policy ---

// What one explore_frontier_step() call works on, handed from stage to stage.
typedef struct frontier_ctx {
  explore_frontier_t *p;
  const explore_config_t *cfg;
  const explore_sense_t *s;
  explore_cmd_t *cmd;
  bool entered;  // the estimate is in another cell than at the previous step
} frontier_ctx_t;

static float round_heading(float yaw_deg) {
  if (yaw_deg > 45.0f && yaw_deg <= 135.0f) {
    return 90.0f;
  }
  if (yaw_deg > 135.0f || yaw_deg <= -135.0f) {
    return 180.0f;
  }
  if (yaw_deg > -135.0f && yaw_deg <= -45.0f) {
    return -90.0f;
  }
  return 0.0f;
}

void explore_frontier_reset(explore_frontier_t *p, const explore_config_t *cfg,
                            const explore_sense_t *s) {
  p->state = EXPLORE_FRONTIER_ALIGN;
  explore_frontier_grid_reset(&p->grid, s->x, s->y, cfg->frontier_cell_m);
  p->plan.target = EXPLORE_FRONTIER_NONE;
  p->plan.move = EXPLORE_FRONTIER_NONE;
  p->plan.dist = 0;
  p->plan.truncated = false;
  explore_wall_reset(&p->wall);
  p->heading_deg = round_heading(s->yaw_deg);
  p->cell = (int16_t)explore_frontier_cell_of(&p->grid, s->x, s->y);
  explore_frontier_mark_visited(&p->grid, p->cell);
  p->waypoint = EXPLORE_FRONTIER_NONE;
  p->plan_ms = 0;
  p->progress_ms = 0;
  p->blocked_ms = 0;
  p->settle_ms = 0;
  p->blocked = 0;
  p->passes = 0;
  p->seen_visited = p->grid.visited;
  p->reversals = 0;
  p->turns = 0;
}

// Body-frame sensor that looks along world move m with the held heading.
static int move_sensor(const explore_frontier_t *p, int move) {
  float rel = angle_diff_deg(90.0f * (float)move, p->heading_deg);
  if (rel > 45.0f && rel <= 135.0f) {
    return EXPLORE_TOF_LEFT;
  }
  if (rel > 135.0f || rel <= -135.0f) {
    return EXPLORE_TOF_BACK;
  }
  if (rel > -135.0f && rel <= -45.0f) {
    return EXPLORE_TOF_RIGHT;
  }
  return EXPLORE_TOF_FRONT;
}

// Stage 1: the zero command, the rays into the grid, the cell of the estimate and the timers.
static frontier_ctx_t frontier_begin(explore_frontier_t *p, const explore_config_t *cfg,
                                     const explore_sense_t *s, explore_cmd_t *cmd) {
  static const float k_rel[4] = {0.0f, 180.0f, 90.0f, -90.0f};  // EXPLORE_TOF_* order
  frontier_ctx_t x = {p, cfg, s, cmd, false};
  cmd->vx = 0.0f;
  cmd->vy = 0.0f;
  cmd->yaw_rate_dps = 0.0f;
  float max_m = (float)cfg->max_range_mm * 0.001f;
  for (int i = EXPLORE_TOF_FRONT; i <= EXPLORE_TOF_RIGHT; ++i) {
    if ((s->fresh & EXPLORE_TOF_BIT(i)) != 0u) {
      float r = s->range_m[i];
      explore_frontier_cast(&p->grid, s->x, s->y, s->yaw_deg + k_rel[i], r, r < max_m);
    }
  }
  int cell = explore_frontier_cell_of(&p->grid, s->x, s->y);
  x.entered = cell != p->cell;
  p->cell = (int16_t)cell;
  explore_frontier_mark_visited(&p->grid, cell);
  p->plan_ms = explore_add_sat_u32(p->plan_ms, s->dt_ms);
  p->progress_ms = explore_add_sat_u32(p->progress_ms, s->dt_ms);
  if (x.entered && cell == p->waypoint) {
    p->progress_ms = 0;
  }
  return x;
}

static void hold_heading(const frontier_ctx_t *x) {
  float err = angle_diff_deg(x->p->heading_deg, x->s->yaw_deg);
  float lim = x->cfg->turn_rate_dps;
  x->cmd->yaw_rate_dps = explore_clampf(YAW_GAIN * err, -lim, lim);
}

static void enter_wall(const frontier_ctx_t *x) {
  explore_wall_reset(&x->p->wall);
  x->p->state = EXPLORE_FRONTIER_WALL;
  x->p->waypoint = EXPLORE_FRONTIER_NONE;
  x->p->plan_ms = 0;
}

// A search from the drone's cell; with nothing left, a new pass over the visited cells.
// Nothing left: forget the visited cells and the given-up ones, and start again.
static void new_pass(explore_frontier_t *p) {
  clear_plane(p->grid.visited_bits);
  clear_plane(p->grid.blocked_bits);
  p->grid.visited = 0;
  explore_frontier_mark_visited(&p->grid, p->cell);
  p->passes++;
  // The camera looks along the held heading: the next pass looks the other way (objects in
  // the corners behind the first pass's heading come into view).
  p->heading_deg = angle_wrap_deg(p->heading_deg + 180.0f);
  p->turns++;
}

// Back and forth without a new cell visited: the target flips between paths as the map does (a
// cell beside a door frame seen free and occupied in turn). REVERSALS_MAX reversals give it up.
static bool livelock(explore_frontier_t *p, int prev_move) {
  if (p->grid.visited != p->seen_visited) {
    p->seen_visited = p->grid.visited;
    p->reversals = 0;
    return false;
  }
  if (prev_move == EXPLORE_FRONTIER_NONE || p->plan.target == EXPLORE_FRONTIER_NONE ||
      p->plan.move != (prev_move + 2) % EXPLORE_FRONTIER_MOVES) {
    return false;
  }
  p->reversals++;
  return p->reversals >= REVERSALS_MAX;
}

static bool frontier_plan(const frontier_ctx_t *x) {
  explore_frontier_t *p = x->p;
  int prev_move = p->plan.move;
  p->plan_ms = 0;
  p->plan = explore_frontier_search(&p->grid, &p->search, p->cell, prev_move);
  if (livelock(p, prev_move)) {
    explore_frontier_block(&p->grid, p->plan.target);
    p->blocked++;
    p->reversals = 0;
    p->plan = explore_frontier_search(&p->grid, &p->search, p->cell, prev_move);
  }
  if (p->plan.target == EXPLORE_FRONTIER_NONE && p->grid.visited > 1u) {
    new_pass(p);
    p->plan = explore_frontier_search(&p->grid, &p->search, p->cell, prev_move);
  }
  if (p->plan.target == EXPLORE_FRONTIER_NONE) {
    return false;
  }
  int wp = explore_frontier_neighbour(p->cell, p->plan.move);
  if (wp != p->waypoint) {
    p->waypoint = (int16_t)wp;
    p->progress_ms = 0;
    p->blocked_ms = 0;
    // A change of direction stops first: sliding round a corner at speed crosses the gaps
    // between the sensor cones (a pillar there was hit at 1.0 m/s in the obstacle room).
    if (p->plan.move != prev_move) {
      p->settle_ms = (uint32_t)(SETTLE_MS_PER_MPS * x->cfg->speed_mps);
    }
  }
  // Never fly toward a sensor that is not fresh (the back one is not required): turn around.
  if ((x->s->fresh & EXPLORE_TOF_BIT(move_sensor(p, p->plan.move))) == 0u) {
    p->heading_deg = angle_wrap_deg(p->heading_deg + 180.0f);
    p->turns++;
  }
  return true;
}

static bool need_plan(const frontier_ctx_t *x) {
  const explore_frontier_t *p = x->p;
  return p->waypoint == EXPLORE_FRONTIER_NONE || x->entered || p->plan_ms >= REPLAN_MS ||
         !explore_frontier_is_passable(&p->grid, p->waypoint);
}

// Distance from the drone to the near edge of the waypoint cell along the move, m.
static float edge_distance(const frontier_ctx_t *x) {
  const explore_frontier_grid_t *g = &x->p->grid;
  int wp = x->p->waypoint;
  float lo_x = g->x0 + (float)(wp % EXPLORE_FRONTIER_DIM) * g->cell_m;
  float lo_y = g->y0 + (float)(wp / EXPLORE_FRONTIER_DIM) * g->cell_m;
  switch (x->p->plan.move) {
    case 0:
      return lo_x - x->s->x;
    case 1:
      return lo_y - x->s->y;
    case 2:
      return x->s->x - (lo_x + g->cell_m);
    default:
      return x->s->y - (lo_y + g->cell_m);
  }
}

// The waypoint is given up when the sensor toward it sees an obstacle before it (for
// confirm_ms), or when it is not reached within three times the time to fly a cell plus 2 s.
static bool waypoint_failed(const frontier_ctx_t *x) {
  explore_frontier_t *p = x->p;
  const explore_config_t *cfg = x->cfg;
  int sensor = move_sensor(p, p->plan.move);
  bool fresh = (x->s->fresh & EXPLORE_TOF_BIT(sensor)) != 0u;
  float clear = edge_distance(x) + cfg->frontier_stop_m;
  bool seen = fresh && x->s->range_m[sensor] < clear;
  p->blocked_ms = explore_hold_ms(p->blocked_ms, seen, x->s->dt_ms);
  float stuck_ms = 3000.0f * cfg->frontier_cell_m / cfg->speed_mps + 2000.0f;
  if (p->blocked_ms <= cfg->confirm_ms && (float)p->progress_ms <= stuck_ms) {
    return false;
  }
  explore_frontier_block(&p->grid, p->waypoint);
  p->blocked++;
  p->blocked_ms = 0;
  p->progress_ms = 0;
  return true;
}

// Where in a cell to aim: its centre, kept frontier_clearance_m from the edge of any neighbour
// that is not passable (a wall on that edge), and inside the cell.
static void aim_point(const frontier_ctx_t *x, float *px, float *py) {
  const explore_frontier_grid_t *g = &x->p->grid;
  int wp = x->p->waypoint;
  float cm = g->cell_m;
  float lo[2] = {g->x0 + (float)(wp % EXPLORE_FRONTIER_DIM) * cm,
                 g->y0 + (float)(wp / EXPLORE_FRONTIER_DIM) * cm};
  float out[2];
  float clr = explore_minf(x->cfg->frontier_clearance_m, cm);
  for (int a = 0; a < 2; ++a) {
    float v = lo[a] + 0.5f * cm;
    if (!explore_frontier_is_passable(g, explore_frontier_neighbour(wp, a + 2))) {
      v = explore_maxf(v, lo[a] + clr);
    }
    if (!explore_frontier_is_passable(g, explore_frontier_neighbour(wp, a))) {
      v = explore_minf(v, lo[a] + cm - clr);
    }
    out[a] = explore_clampf(v, lo[a] + 0.1f * cm, lo[a] + 0.9f * cm);
  }
  *px = out[0];
  *py = out[1];
}

// Largest speed toward a sensor: proportional to its range beyond frontier_stop_m.
static float brake_cap(const frontier_ctx_t *x, int sensor) {
  if ((x->s->fresh & EXPLORE_TOF_BIT(sensor)) == 0u) {
    return BLIND_SPEED_MPS;
  }
  float r = x->s->range_m[sensor] - x->cfg->frontier_stop_m;
  return explore_maxf(x->cfg->frontier_brake_gain * r, 0.0f);
}

// Keeps the direction of travel near one sensor axis: the smaller body component at most
// wall_slope_max times the larger one (but wall_slope_min_mps always), as the wall follower
// does. A diagonal move flies where no sensor looks: a pillar between the back and left cones
// was hit at 1.0 m/s in the obstacle room before this bound.
static void limit_slope(const explore_config_t *cfg, float *vx, float *vy) {
  bool x_major = explore_absf(*vx) >= explore_absf(*vy);
  float major = x_major ? explore_absf(*vx) : explore_absf(*vy);
  float lim = explore_maxf(cfg->wall_slope_max * major, cfg->wall_slope_min_mps);
  if (x_major) {
    *vy = explore_clampf(*vy, -lim, lim);
  } else {
    *vx = explore_clampf(*vx, -lim, lim);
  }
}

// The world-frame velocity toward the aim point, turned into the body frame and braked.
static void fly_to_waypoint(const frontier_ctx_t *x) {
  const explore_sense_t *s = x->s;
  float px = 0.0f;
  float py = 0.0f;
  aim_point(x, &px, &py);
  float dx = px - s->x;
  float dy = py - s->y;
  float d = angle_sqrtf(dx * dx + dy * dy);
  if (!(d > 0.001f) || explore_absf(angle_diff_deg(x->p->heading_deg, s->yaw_deg)) > YAW_GATE_DEG) {
    return;
  }
  float wx = x->cfg->speed_mps * dx / d;
  float wy = x->cfg->speed_mps * dy / d;
  float c = angle_cos_deg(s->yaw_deg);
  float sn = angle_sin_deg(s->yaw_deg);
  float vx = wx * c + wy * sn;
  float vy = -wx * sn + wy * c;
  limit_slope(x->cfg, &vx, &vy);
  vx = explore_clampf(vx, -brake_cap(x, EXPLORE_TOF_BACK), brake_cap(x, EXPLORE_TOF_FRONT));
  vy = explore_clampf(vy, -brake_cap(x, EXPLORE_TOF_RIGHT), brake_cap(x, EXPLORE_TOF_LEFT));
  x->cmd->vx = vx;
  x->cmd->vy = vy;
}

static void frontier_align(const frontier_ctx_t *x) {
  hold_heading(x);
  if (explore_absf(angle_diff_deg(x->p->heading_deg, x->s->yaw_deg)) < ALIGN_DONE_DEG) {
    x->p->state = EXPLORE_FRONTIER_GO;
  }
}

static void frontier_go(const frontier_ctx_t *x) {
  explore_frontier_t *p = x->p;
  if (p->cell == EXPLORE_FRONTIER_NONE) {
    enter_wall(x);
    return;
  }
  if (need_plan(x) && !frontier_plan(x)) {
    enter_wall(x);
    return;
  }
  if (waypoint_failed(x) && !frontier_plan(x)) {
    enter_wall(x);
    return;
  }
  hold_heading(x);
  if (p->settle_ms > 0u) {
    p->settle_ms -= p->settle_ms < x->s->dt_ms ? p->settle_ms : x->s->dt_ms;
    return;
  }
  fly_to_waypoint(x);
}

// Wall-following until the drone is back in the grid and a search finds a target.
static void frontier_wall(const frontier_ctx_t *x) {
  explore_frontier_t *p = x->p;
  explore_wall_params_t par = explore_wall_base_params(x->cfg);
  (void)explore_wall_step(&p->wall, x->cfg, &par, x->s, x->cmd);
  if (p->plan_ms < RETRY_MS || p->cell == EXPLORE_FRONTIER_NONE) {
    return;
  }
  if (frontier_plan(x)) {
    p->turns += p->wall.turns;
    p->state = EXPLORE_FRONTIER_GO;
  }
}

void explore_frontier_step(explore_frontier_t *p, const explore_config_t *cfg,
                           const explore_sense_t *s, explore_cmd_t *cmd) {
  frontier_ctx_t x = frontier_begin(p, cfg, s, cmd);
  switch (p->state) {
    case EXPLORE_FRONTIER_ALIGN:
      frontier_align(&x);
      break;
    case EXPLORE_FRONTIER_GO:
      frontier_go(&x);
      break;
    default:
      frontier_wall(&x);
      break;
  }
}
