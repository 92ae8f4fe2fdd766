/* The maglev controller as a firmware loop would run it, on a stand-in for
 * the rig: at rest at the operating point, then with the ball 0.5 mm below
 * the reference. Prints the commands; exits 1 when one is wrong.
 *
 * The expected values are the spec's (examples/maglev/maglev.json): at rest
 * (gap 20 mm, reference 20 mm) the command is plant.operating_point.u0 =
 * 1.2 V, the input that holds the ball there; with a larger gap it rises
 * above 1.2 V at once (more current pulls the ball up) and stays inside
 * actuator.range [0, 12] V. 1e-6 V covers float32's rounding of 1.2 and
 * q31's command format. The same code runs the fixed-point controller
 * (integers in Q-formats, with the header's conversions) and the float one. */
#include <stdio.h>

#include "maglev.h"

#ifdef MAGLEV_U_SCALE
static void start(maglev_state_t *s, double gap_mm) { maglev_init(s, maglev_y_from_value(gap_mm)); }
static double step(maglev_state_t *s, double ref_mm, double gap_mm) { return maglev_step_value(s, ref_mm, gap_mm); }
#else
static void start(maglev_state_t *s, double gap_mm) { maglev_init(s, gap_mm); }
static double step(maglev_state_t *s, double ref_mm, double gap_mm) { return (double)maglev_step(s, ref_mm, gap_mm); }
#endif

int main(void) {
  maglev_state_t s;
  double u;
  int k;
  int wrong = 0;

  start(&s, 20.0);
  u = step(&s, 20.0, 20.0);
  printf("at rest: u = %.6f V\n", u);
  if (!(u - 1.2 <= 1e-6 && 1.2 - u <= 1e-6)) { /* false for a NaN too */
    printf("FAIL: the command at rest is not the operating point's 1.2 V\n");
    wrong = 1;
  }
  for (k = 0; k < 20; ++k) {
    u = step(&s, 20.0, 20.5);
    if (k < 3 || k == 19) printf("gap 20.5 mm, sample %d: u = %.6f V\n", k, u);
    if (!(u >= 0.0 && u <= 12.0)) {
      printf("FAIL: sample %d: the command leaves the actuator range [0, 12] V\n", k);
      wrong = 1;
    }
    if (k == 0 && !(u > 1.2)) {
      printf("FAIL: the command does not rise above 1.2 V when the ball falls\n");
      wrong = 1;
    }
  }
  return wrong;
}
