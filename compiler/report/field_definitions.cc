#include "compiler/report/field_definitions.h"

#include <string_view>
#include <utility>

namespace qlcc::report {
namespace {

// Each pattern is a JSON pointer with "*" for an array index or a map key;
// what a definition calls y and u are the plant's output and input in the
// spec's units (plant.units), as deviations from the operating point unless it
// says otherwise.
constexpr std::pair<std::string_view, std::string_view> kFields[] = {
    {"/adjoint_bandwidth/omega_a",
     "Omega_a = sqrt(2) wn exp(-(sigma/wd) atan(wd/sigma)), sigma = zeta wn, wd = wn sqrt(1 - zeta^2) (sqrt(2) wn / e "
     "at zeta = 1), rad/s, float64: the bandwidth of the reference class. adjoint_bandwidth is null when the design "
     "stopped earlier (no step reference, no controller exists, no sample time, no settling or rise time)."},
    {"/adjoint_bandwidth/wn",
     "Natural frequency of the prototype F_d = wn^2 / (s^2 + 2 zeta wn s + wn^2), rad/s: the larger of 4 / (zeta ts) "
     "(2 % settling rule) and tau(zeta) / tr, tau the exact 10-90 % rise time of F_d at wn = 1 (bisection on its "
     "closed-form step response); an absent spec gives nothing; binding names the larger (settling_time on a tie)."},
    {"/adjoint_bandwidth/zeta",
     "Prototype damping from the overshoot spec OS %: zeta = -ln(OS/100) / sqrt(pi^2 + ln(OS/100)^2) (1 at OS = 0), "
     "0.70710678 without one. The servo, ADRC and PID dominant pole pair repeats this computation with OS times 0.8 "
     "(the factor is on OS, not on zeta: 5 % gives 0.690 here, 4 % gives 0.716 there), so it is more damped and, from "
     "settling, slower, before the speed search scales it."},
    {"/codegen/files/*/bytes",
     "length in bytes of the emitted file's text, exactly as written to the output folder (codegen-model.json "
     "included, report.json and report.md not); the list is sorted by name and empty when no code was emitted."},
    {"/codegen/fixed_point/input_box_raw/r",
     "[lo, hi] of the absolute raw r the state bounds hold for: round((y0 - a) 2^f_r) and round((y0 + a) 2^f_r), each "
     "saturated to the W-bit word, a = max(|lo|, |hi|) of the r range (deviations), f_r the frac_bits of r, y0 the "
     "operating point's output (0 without one)."},
    {"/codegen/fixed_point/input_box_raw/y",
     "as /codegen/fixed_point/input_box_raw/r for y: round((y0 -+ a) 2^f_y), a = max(|lo|, |hi|) of the y range, "
     "saturated to the word."},
    {"/codegen/fixed_point/max_coefficient_error",
     "max |raw 2^-f_c - c| / |c| over the multiplied terms of every row (u, x+, init), c the float64 coefficient and "
     "raw 2^-f_c the one the C uses: the largest relative quantization error of a kept coefficient, a fraction; "
     "dropped coefficients are not included (they count in rows/*/error_bound)."},
    {"/codegen/fixed_point/offsets_raw/r0",
     "y0 in the format of r, round(y0 2^f_r) saturated to the word, y0 the operating point's output: the C subtracts "
     "it, with saturation, from its absolute raw r; 0 without an operating point (y0 = u0 = 0)."},
    {"/codegen/fixed_point/offsets_raw/u0",
     "u0, the operating point's input, in the format of u: round(u0 2^f_u) saturated to the word; the C adds it to the "
     "raw command u before the clamp to the absolute limits; 0 without an operating point."},
    {"/codegen/fixed_point/offsets_raw/y0",
     "y0 in the format of y, round(y0 2^f_y) saturated to the word: subtracted, with saturation, from the raw y; 0 "
     "without an operating point."},
    {"/codegen/fixed_point/rows/*/acc_frac_bits",
     "f_acc, fraction bits of the row's 2W-bit accumulator: from min over its terms of f_max(c) + f_s (f_max(c) the "
     "largest f with |c| 2^f <= 2^(W-1) - 1, at most 2W - 2; f_s the operand's frac_bits), lowered until the worst sum "
     "fits 0.99 (2^(2W-1) - 1): q15 sum |raw_c| 2^(W-1-sh) + terms, sh = f_c + f_s - f_acc; q31 sum |raw_c| 2^(W-1) "
     "with f_c = f_acc - f_s. out_frac_bits for a row without terms."},
    {"/codegen/fixed_point/rows/*/dropped",
     "count of the row's non-zero coefficients c not multiplied: raw = round(c 2^f_c) = 0 (f_c = f_max(c) for q15, "
     "f_acc - f_s for q31), or for q15 a product shift sh >= 2W - 1; each is in error_bound as |c| 2^(W-1-f_s)."},
    {"/codegen/fixed_point/rows/*/error_bound",
     "bound on |acc 2^-f_acc - sum c_k s_k| over every operand value of the word (|s| <= 2^(W-1-f_s)), c_k the float64 "
     "coefficients, before the store, in the units of the row's output (input units for u): sum over terms of |c - raw "
     "2^-f_c| 2^(W-1-f_s), plus 2^-(f_acc+1) per shifted product, plus |c| 2^(W-1-f_s) per dropped coefficient; the "
     "store's rounding and saturation are not included."},
    {"/codegen/fixed_point/rows/*/error_bound_output_steps",
     "error_bound 2^out_frac_bits: the same bound in steps (least significant bits) of the row's output format."},
    {"/codegen/fixed_point/rows/*/out_frac_bits",
     "frac_bits of the row's result: that of u for row u, that of state i for x[i]+ and x[i] at init; the store shifts "
     "the accumulator right by min(f_acc - out_frac_bits, 2W - 1) (left when negative) with rounding to nearest, ties "
     "towards +infinity ((acc + 2^(sh-1)) >> sh, an arithmetic shift), and saturates it to the word."},
    {"/codegen/fixed_point/rows/*/terms",
     "count of the products the row multiplies: its non-zero coefficients (u: Cc, Dr, Dy on x, r, y; x[i]+: row i of "
     "Ac, Br, By, Bv on x, r, y, v; x[i] at init: init_per_y on y) not dropped; coefficients that are exactly 0 are in "
     "neither count."},
    {"/codegen/fixed_point/signals/*/bound",
     "the largest |value| the format of r, y or u must hold, before headroom: |offset| + max(|lo|, |hi|) of its "
     "deviation range, offset y0 for r and y, u0 for u (0 without an operating point); ranges per bound_source "
     "(defaults: r [min(step_min, 0), max(step_max, 0)] or mean +- 4 sigma, y the r range widened by half its width "
     "each side, u the limits); output units for r, y, input units for u."},
    {"/codegen/fixed_point/signals/*/frac_bits",
     "f of the format, raw = round(value 2^f) (to nearest, halves away from zero) saturated to the signed W-bit word "
     "(W = 16 for q15, 32 for q31): the largest integer f with headroom bound 2^f <= 2^(W-1) - 1 (W - 1 for a zero "
     "bound); may be negative or exceed W - 1; q_format is Q(W-1-f).f."},
    {"/codegen/fixed_point/signals/*/headroom",
     "the factor on bound in the choice of frac_bits: 1 for r, y and u (the C saturates values outside the declared "
     "ranges)."},
    {"/codegen/fixed_point/states/*/bound",
     "bound on |x_i| of controller state i, its own units, before headroom: sum_j G_ij w_j + max_k |(Ac^k x0)_i|, G_ij "
     "= sum_k |(Ac^k [Br By Bv])_ij| for k < min(4 ln(1e-12)/ln(rho) + 64, 2000000) (rho the largest stable "
     "|eigenvalue|), w the largest |deviation| of the r, y and u ranges, x0 = init_per_y w_y. A state a mode with "
     "|lambda| >= 1 - 1e-9 reaches: max(sum_j |M_ij| w_j, peak |x_i| of the float64 quantized-loop runs), M the "
     "least-squares map from (r, y, v) to the rest state with u = v."},
    {"/codegen/fixed_point/states/*/frac_bits",
     "as /codegen/fixed_point/signals/*/frac_bits with the state's bound and headroom; the output format of its x[i]+ "
     "and x[i] at init rows."},
    {"/codegen/fixed_point/states/*/headroom",
     "the factor on bound in the choice of frac_bits: 2 for every state (the format holds twice the bound)."},
    {"/codegen/quantized_loop/spectral_radius_quantized",
     "max |eigenvalue| of the unsaturated sampled linear loop (v = u, r = 0) of the exact ZOH plant at T (a nonlinear "
     "plant's linearization; the one-sample delay when computation_delay = 1) with the coefficients the C multiplies "
     "by (raw 2^-f, dropped terms 0, or rounded to float32); compare /verification/sampled_loop/max_pole_modulus. The "
     "check fails unless it is < 1."},
    {"/codegen/quantized_loop/state_saturations",
     "count of controller-state stores (x+ and init rows) whose rounded value left [-2^(W-1), 2^(W-1) - 1] and was "
     "saturated, over the three runs of /codegen/quantized_loop/worst_u_deviation; fixed point only (0 for float32); "
     "any saturation fails the check."},
    {"/codegen/quantized_loop/u_deviation_limit",
     "0.05 (max - min) of the actuator limits, input units: the scale worst_u_deviation is stated against, not a pass "
     "criterion (passed needs only spectral_radius_quantized < 1 and no state saturation)."},
    {"/codegen/quantized_loop/worst_u_deviation",
     "max |v - v64| over the samples of three runs, input units: v the saturated command of the emitted arithmetic "
     "(bit-exact fixed-point model, or float32), v64 that of the float64 update, each in closed loop from rest on the "
     "verification's plant advanced by one exact zero-order-hold step of T per sample (no sub-steps; a nonlinear plant "
     "integrated over T), r stepped at k = 0 to the largest, the most negative and 1 % of the largest reference (mean "
     "+- 2 sigma if random), 2000 samples each, no load or noise."},
    {"/codegen/state_bytes",
     "sizeof(<prefix>_state_t), each type aligned to its width w: fixed point w n (w = 2 for q15, 4 for q31), floating "
     "point w n + 1 (x[n] and a uint8_t fault flag) rounded up to a multiple of w (w = 4 float32, 8 float64); 1 for n "
     "= 0; n the controller order. Present only when code was emitted."},
    {"/codegen/step_cost/cortex_m4/fixed_overhead", "F on the Cortex-M4: 40 for both layouts."},
    {"/codegen/step_cost/cortex_m4/instruction_bound",
     "m (w M + s R + F) with the Cortex-M4 constants of this block and the host's M and R: the most instructions one "
     "step may execute under QEMU (one instruction per translation block), an integer bound, not a measurement; the "
     "cortex_m4 block is null for floating point."},
    {"/codegen/step_cost/cortex_m4/instructions_per_mac",
     "w on the Cortex-M4 (Thumb-2, -Os): unrolled 3 (q31) or 4 (q15), tables 7 (q31) or 11 (q15)."},
    {"/codegen/step_cost/cortex_m4/instructions_per_row", "s on the Cortex-M4: 16 unrolled, 40 tables."},
    {"/codegen/step_cost/cortex_m4/margin", "m on the Cortex-M4: 1 unrolled, 2 tables."},
    {"/codegen/step_cost/fixed_overhead",
     "F, host (x86-64) instructions of a step besides its terms and stores (call, frame, inputs, clamp): 12 for "
     "floating point, 24 for the unrolled fixed-point step, 12 for the fixed-point table loops."},
    {"/codegen/step_cost/instruction_bound",
     "m (w M + s R + F) with the host constants of this block: the most instructions one step may execute on the host "
     "(the callgrind count of the benchmark is checked against it), an integer bound, not a measurement. step_cost is "
     "present only when code was emitted."},
    {"/codegen/step_cost/instructions_per_mac",
     "w, host instructions per multiply-accumulate as the emitted C writes it: 2 for floating point; unrolled fixed "
     "point 4 (q31) or 6 (q15); fixed-point tables 8 (q31) or 13 (q15)."},
    {"/codegen/step_cost/instructions_per_row",
     "s, host instructions per stored row: 1 for floating point, 12 for the unrolled fixed-point step, 24 for the "
     "fixed-point table loops."},
    {"/codegen/step_cost/macs",
     "M, multiply-accumulates of one step: fixed point, the terms of the u row and the x+ rows (as "
     "/codegen/fixed_point/rows/*/terms; init rows not counted); floating point, (n + 2) + n (n + 3) (Cc, Dr, Dy; Ac, "
     "Br, By, Bv per state), n the controller order."},
    {"/codegen/step_cost/margin",
     "m, the factor for the compiler's choices: 2 for floating point and the fixed-point table loops, 1 for the "
     "unrolled fixed-point step."},
    {"/codegen/step_cost/stored_rows", "R = n + 1, the rows one step stores: u and the n controller states."},
    {"/codegen/target_size/bss_bytes",
     ".bss (zero-initialized data) of that object, bytes, as /codegen/target_size/text_bytes; the caller-owned state "
     "is not in it (/codegen/state_bytes)."},
    {"/codegen/target_size/data_bytes",
     ".data (initialized writable data) of that object, bytes, as /codegen/target_size/text_bytes."},
    {"/codegen/target_size/text_bytes",
     ".text in bytes of the unlinked object arm-none-eabi-gcc makes from the emitted <prefix>.c (-std=c99 -Os -mthumb "
     "-mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections -c), as arm-none-eabi-size (Berkeley "
     "format) prints it: code and the static const tables. Present only when measured is true."},
    {"/comparison/scenario/duration_s",
     "length of every row's run, s: max(5, 20 specs.settling_time_s), 0.2 s standing in for a missing settling-time "
     "spec; round(duration_s / T) samples of 10 plant sub-steps each."},
    {"/comparison/scenario/load_seed",
     "seed of the random load's generator (mt19937_64, polar-method Gaussians), 20261212, the same for every row, so "
     "every row sees the same realization."},
    {"/comparison/scenario/noise/bandwidth",
     "Omega of the sensor noise's unit-H2 third-order Butterworth colouring filter, rad/s, sampled exactly at T; null: "
     "white noise, independent samples of standard deviation sigma."},
    {"/comparison/scenario/noise/seed", "seed of the sensor noise's generator, 20261213, the same for every row."},
    {"/comparison/scenario/noise/sigma",
     "standard deviation of the noise added to each sample of the measurement the controller reads, output units (the "
     "spec's noise.sigma); the recorded y stays the plant's output. noise is null without sensor noise."},
    {"/comparison/scenario/random_load/bandwidth",
     "Omega of the load's colouring filter F_Omega(s) = sqrt(3/Omega) Omega^3 / (s^3 + 2 Omega s^2 + 2 Omega^2 s + "
     "Omega^3), unit H2 norm, rad/s; sampled exactly at the sub-step T/10, started stationary."},
    {"/comparison/scenario/random_load/mean", "mean of the random load d, input units (the spec's disturbance.mean)."},
    {"/comparison/scenario/random_load/sigma",
     "standard deviation of the random load d = mean + sigma (F_Omega w), w unit white noise, input units (the spec's "
     "disturbance.sigma); d is added at the plant input to the applied command at every plant sub-step from t = 0."},
    {"/comparison/scenario/step",
     "the reference step, output units: reference.step.max (the positive step), r = y0 + step from sample 0; each "
     "row's float64 controller on the saturated sampled loop of the linear plant model (a nonlinear plant's "
     "linearization). comparison is null without a step reference, a random load or an implementation block."},
    {"/comparison/scenario/window_start_s",
     "0.5 duration_s: overshoot and rise time are taken on the fine grid for t <= window_start_s, deviation_rms and "
     "sigma_u over the samples with t >= window_start_s."},
    {"/design/adrc/achieved_observer_poles_z",
     "eig(Phi - L C Phi) of the discrete current-form ESO: Phi = e^(A_e T) of the (n + 1)-state integrator chain (n "
     "the plant's relative degree), C = [1, 0, .., 0], L = L1..L(n+1) of /design/gains, placed (n + 1)-fold at exp(-wo "
     "T); a repeated root, so each copy is only determined to about eps^(1/(n + 1))."},
    {"/design/adrc/l_continuous",
     "The continuous ESO gains l_i = C(n + 1, i) wo^i, i = 1..n + 1 (C(.,.) the binomial coefficient), so that det(sI "
     "- A_e + l C) = (s + wo)^(n + 1); they define the continuous loop of /design/closed_loop_poles/continuous, not "
     "the emitted controller, which uses the discrete L."},
    {"/design/adrc/observer_bandwidth_rad_s",
     "wo = observer_bandwidth_ratio * wc, rad/s (the same number as /design/gains/wo)."},
    {"/design/adrc/observer_bandwidth_ratio",
     "wo / wc as used: controller.observer_bandwidth_ratio (default 5), multiplied by 1.5 (up to 60) only while no wc "
     "at the smaller ratio gave a design meeting every spec; the same number as "
     "/design/pole_selection/observer_ratio."},
    {"/design/alternatives/*/limit_usage",
     "The largest limit_usage (as conventions.metrics, 1 = a limit touched) over the runs of that alternative's own "
     "design verification: its declared steps (reference.step_max and step_min) from rest, float64 controller, linear "
     "plant model, automatic run length; 0 when it has no design verification (no controller was produced)."},
    {"/design/alternatives/*/settling_time_s",
     "The worst settling_time_s (as conventions.metrics) over the same runs as its limit_usage, s; inf when a run ends "
     "outside the band; 0 when the alternative produced no controller."},
    {"/design/closed_loop_poles/continuous",
     "Servo: the n + 1 target poles at scale s = /design/search/speed, in this order: -zeta wn s +- j wn s sqrt(1 - "
     "zeta^2) (real -zeta wn s and -1.05 zeta wn s when zeta >= 1), then -far_pole_ratio (1 + 0.1 i) wn s, i = 0, 1, "
     ".. (/design/pole_selection). ADRC: eigenvalues of the continuous plant in loop with the continuous ESO "
     "(l_continuous) and law, v = u. rad/s."},
    {"/design/closed_loop_poles/discrete",
     "Servo: eig(A_aug - B_aug F), A_aug = [Ad, 0; -T C, 1], B_aug = [Bd; 0], F = [K, -k_i] / gain_boost (the "
     "placement before the boost): the state-feedback poles without the observer's, those of v = N u at N = 1 / "
     "gain_boost (a computation delay adds the held command w as a state, A_aug = [Ad, Bd, 0; 0, 0, 0; -T C, 0, 1], "
     "B_aug = [0; 1; 0], F = [K, k_w, -k_i] / gain_boost, and a pole at 0). ADRC: every eigenvalue of the sampled "
     "loop, ZOH plant (delayed one sample when implementation.computation_delay = 1) with the discrete controller, N = "
     "1."},
    {"/design/controller/Ac",
     "Each sample k, in deviations from the operating point (r, y minus y0; u, v minus u0; r and y enter separately, "
     "no e = r - y input): u_k = Cc x_k + Dr r_k + Dy y_k, v_k = min(max(u_k, min), max), x_(k+1) = Ac x_k + Br r_k + "
     "By y_k + Bv v_k, float64 design coefficients. Ac (rows): servo [Ad (I - L C), 0; -k_aw Cc + e_eta'] (with a "
     "delay [Ad (I - L C), Bd, 0; 0; -k_aw Cc + e_eta']); ADRC Phi (I - L C); PID [1 - T/tt, -T/tt; 0, a], a = Tf / "
     "(Tf + T), Tf = td / n; tf [Af, 0; Bk Cf - L Dk Cf, Ak - L Ck]. Ad, Bd, C: the ZOH plant (/design/servo/plant_zoh "
     "for the servo); Phi, Gamma: the ZOH ESO chain; (Af, Bf, Cf, Df): F_d(z) by ZOH; (Ak, Bk, Ck, Dk): K G_C by "
     "Tustin; L the observer or anti-windup gain."},
    {"/design/controller/Br",
     "Input of r_k in the state update of /design/controller/Ac: servo [0, .., 0, T] (eta_(k+1) = eta_k + T (r_k - "
     "y_k) + k_aw (v_k - u_k)); ADRC all 0 (r enters only through Dr); PID [kp T / ti - (T / tt) Dr, 0]; tf [Bf; Bk Df "
     "- L Dr]."},
    {"/design/controller/Bv",
     "Input of the applied command v_k = sat(u_k) (deviation from u0) in the state update, the anti-windup path: servo "
     "[Bd; k_aw] (observer driven by v, integrator back-calculation; with a delay [0; 1; k_aw]); ADRC Gamma, the ZOH "
     "of b0 e_n over T; PID [T / tt, 0]; tf [0; L] (all 0 without anti-windup)."},
    {"/design/controller/By",
     "Input of the measurement y_k (deviation from y0) in the state update: servo [Ad L; -T - k_aw Dy] (with a delay "
     "[Ad L; 0; -T - k_aw Dy]); ADRC Phi L; PID [-kp T / ti - (T / tt) Dy, (1 - a) kd]; tf [0; -Bk - L Dy]."},
    {"/design/controller/Cc",
     "Row of u_k = Cc x_k + Dr r_k + Dy y_k: servo [-K (I - L C), k_i] (with a delay [-K (I - L C), -k_w, k_i]); ADRC "
     "-(Kz / b0)(I - L C), Kz = [k1..kn, 1], C = [1, 0, .., 0]; PID [1, 1]; tf [Dk Cf, Ck]."},
    {"/design/controller/Dr",
     "Direct term of r in u: servo 0; ADRC k1 / b0; PID kp b (kp signed); tf Dk Df (the direct terms of C(z) and "
     "F_d(z))."},
    {"/design/controller/Dy",
     "Direct term of y in u (the feedback sign lives here): servo -K L; ADRC -(Kz L) / b0; PID -(kp + kd), kd = kp td "
     "/ (Tf + T); tf -Dk."},
    {"/design/controller/init_per_y",
     "Bumpless start: at rest at the measurement y0 (a deviation, r = y0) the state is x0 = init_per_y * y0, holding u "
     "at the plant's rest input: servo [x_rest; (u_rest + K x_rest) / k_i] (delay: [x_rest; u_rest; (u_rest + K x_rest "
     "+ k_w u_rest) / k_i]); ADRC [1, 0, .., 0, -b0 u_rest]; PID [u_rest - kp (b - 1), kd]; tf [(I - Af)^-1 Bf; the "
     "integrator's state giving u_rest, else 0]; x_rest, u_rest the ZOH plant's rest state and input per unit output."},
    {"/design/controller/order",
     "nc, the number of controller states (rows of Ac, entries of state_names): servo n + 1 (n + 2 with a computation "
     "delay), n the plant order; ADRC the relative degree + 1; PID 2; tf and fixed the pre-filter's 2 plus the order "
     "of G_C."},
    {"/design/controller/sample_time",
     "T, s: the sample period the controller is designed, verified and emitted at (implementation.sample_time_s)."},
    {"/design/gains/*",
     "Servo: K1..Kn = gain_boost F_x, the state feedback on the sampled plant realization /design/servo/plant_zoh, k_i "
     "= -gain_boost F_eta (u = -K xbar + k_i eta, xbar = xhat + L (y - C xhat) the current estimate), k_w only with a "
     "computation delay, k_aw = (1 - exp(-T / Tt)) / k_i with Tt = 1 / min |target pole| (the anti-windup ratio fixed "
     "at 1), L1..Ln the current observer's gain. ADRC: b0 (controller.b0, else the plant's high-frequency gain), wc = "
     "speed * pole_selection.wn, wo (rad/s), k_j = C(n, j - 1) wc^(n - j + 1), L1..L(n + 1) the discrete ESO's. PID: "
     "kp signed, ti, td (s), b, n = 10 (not tuned), tt = max(sqrt(ti td), T) (ti / 2 when td = 0), s. tf: K, or "
     "K_closest when no K is admissible; none for fixed."},
    {"/design/pole_selection/far_pole_ratio",
     "Servo: the extra real target poles lie at -far_pole_ratio (1 + 0.1 i) wn s, i = 0, 1, .. (s the pole scale): 3, "
     "or 1.5 when the reported design comes from the fallback shape with nearer extra poles. ADRC and PID: the unused "
     "default 3."},
    {"/design/pole_selection/observer_ratio",
     "Servo: the observer poles are observer_ratio times the first n poles of the target pattern at the same scale: 4, "
     "or 2 / 8 for the slow / fast observer fallback shapes. ADRC: wo / wc, as /design/adrc/observer_bandwidth_ratio. "
     "PID: the unused default 4."},
    {"/design/pole_selection/wn",
     "Natural frequency of the dominant pair at scale 1, rad/s: wn = max(4 / (zeta ts*), tau(zeta) / tr*) over the "
     "given settling and rise time specs, tau(zeta) the exact 10-90 % rise time at wn = 1, zeta the 0.8-tightened "
     "damping (before any fallback shape); no 0.8 on wn itself, so with settling binding wn = /adjoint_bandwidth/wn * "
     "/adjoint_bandwidth/zeta / zeta, zeta the tightened damping (a damped fallback shape reports zeta = 0.95 but "
     "keeps this wn). wn_from names the binding spec."},
    {"/design/pole_selection/zeta",
     "Damping of the dominant pair: zeta = -ln(OS) / sqrt(pi^2 + ln(OS)^2) with OS = 0.8 specs.overshoot_pct / 100 (1 "
     "for a 0 % spec, 0.70710678 without one), while /adjoint_bandwidth/zeta uses the full overshoot spec; a servo "
     "from a damped fallback shape reports max(zeta, 0.95)."},
    {"/design/predicted/duration_s",
     "Length of each predicted run, s: the run length of the design's own float64 verification (automatic, as "
     "conventions.run_lengths), which the shipped verification reuses, so normally equal to "
     "/verification/simulation/duration_s."},
    {"/design/predicted_quasilinear/N",
     "The gain of v = N u in the prediction. Servo, ADRC, PID: the principal root (continued from N = 1, the largest) "
     "in (0, 1] of the sampled loop's quasilinear equation for the reference class sigma_r = max |declared step|, mean "
     "0, bandwidth /adjoint_bandwidth/omega_a; tf and fixed: the largest N of the continuous loop at K "
     "(/design/tf/at_K). Block absent unless 0 < N <= 1."},
    {"/design/predicted_quasilinear/duration_s", "As /design/predicted/duration_s: the same run length, s."},
    {"/design/search/evaluations",
     "Candidate designs the search judged by simulation: servo and ADRC the speed-search evaluations summed over the "
     "pole shapes or observer ratios tried (boosted servo: one per scale, each after its own boost fixed point; "
     "back-off retries not counted); PID the tuning's cost evaluations plus the final judgment; 0 for tf and fixed."},
    {"/design/search/speed",
     "The searched speed parameter (speed_meaning): servo the scale s of every target and observer pole; ADRC wc / "
     "pole_selection.wn; PID |kp|; tf the chosen K (1 for fixed). Servo and ADRC: the fastest admissible value, found "
     "by halving/doubling from 1 (servo) or 2 (ADRC) and geometric bisection to a relative 2e-3 (1e-2 for a boosted "
     "servo). Admissible: the sampled loop at N = 1 is stable and the search's float64 verification passes: the step "
     "ladder on the linear plant (2 sub-steps per sample) against the specs tightened by 2 %, the effort inside 1 - "
     "effort_margin for the inactive intent, the random inputs' predicted figures, each uncertain plant corner, and a "
     "nonlinear plant's extreme steps."},
    {"/design/servo/achieved_observer_poles_z",
     "eig(Ad - L C Ad) of the current observer with the gains L1..Ln (the estimation error obeys e_(k+1) = Ad (I - L "
     "C) e_k), to compare with observer_poles_z."},
    {"/design/servo/gain_boost",
     "Intent boost: b = 1 / N(b), the fixed point (secant iteration to a relative residual 1e-10, at most 60 steps) of "
     "multiplying the placed K and k_i by b and re-solving the principal sampled quasilinear N of the boosted loop, so "
     "that v = N u has the requested poles; included in /design/gains. 1 for intent inactive."},
    {"/design/servo/observer_poles_s",
     "Requested continuous observer poles, rad/s: observer_ratio times the first n poles of the target pattern at the "
     "same scale (for n = 1 the single real pole -zeta wn s)."},
    {"/design/servo/observer_poles_z", "exp(o_i T) of observer_poles_s, the targets of the observer placement."},
    {"/design/servo/plant_zoh/A",
     "A (rows) of the sampled plant the servo's K and L are computed on: x[k+1] = A x[k] + B v[k], y[k] = C x[k] + D "
     "v[k], the zero-order hold at the sample time (A = e^(Ac T), B = int_0^T e^(Ac s) ds Bc) of the compiler's "
     "continuous realization of the plant (observable canonical form of its transfer function, balanced by a diagonal "
     "similarity, SLICOT TB01ID's scaling; the matrices are given here, so nothing needs that scaling); y and v in "
     "deviations from the operating point."},
    {"/design/servo/plant_zoh/B", "B (rows) of the sampled plant of /design/servo/plant_zoh/A: the input column."},
    {"/design/servo/plant_zoh/C", "C (rows) of the sampled plant of /design/servo/plant_zoh/A: the output row."},
    {"/design/servo/plant_zoh/D",
     "D (rows) of the sampled plant of /design/servo/plant_zoh/A: the direct term, 0 for the strictly proper plants "
     "the servo accepts."},
    {"/design/servo/requested_poles_z",
     "exp(s_i T) of the target poles /design/closed_loop_poles/continuous (with a computation delay one more at z = "
     "0), the targets of the state-feedback placement."},
    {"/design/tf/admissible",
     "K intervals [lower, upper] where every constraint of /design/tf/constraints holds: the intersection of their "
     "interval lists; empty when no K is admissible (then a closest gain is reported)."},
    {"/design/tf/at_K/crossover_frequency",
     "Gain crossover of L(jw) = K G_C(jw) G_P(jw) at the chosen K, rad/s: the largest w in [1e-4 wn_f, pi / (2T)] with "
     "|L| = 1 (wn_f = /design/tf/prefilter/wn), from a 2000-point log grid scanned from the top and bisection; pi / "
     "(2T) when |L| > 1 there, 0 when |L| < 1 on the whole grid. Also the Tustin prewarping frequency."},
    {"/design/tf/at_K/effective_gain",
     "K_e = K N at the chosen K, N the largest solution in (0, 1] of the continuous quasilinear gain equations for u = "
     "K G_C (r - y) (no pre-filter) with the reference class sigma_r = max |declared step|, mean 0, bandwidth "
     "/adjoint_bandwidth/omega_a; 0 without a solution."},
    {"/design/tf/at_K/s_poles",
     "The S-poles at K: roots of den_C den_P + K_e num_C num_P (continuous, rad/s), K_e = at_K/effective_gain; empty "
     "without a quasilinear solution."},
    {"/design/tf/at_K/static_error",
     "|1 / (1 + K C0 P0)| at the chosen K, C0 = G_C(0), P0 = G_P(0), a fraction of the step; 0 when a free integrator "
     "makes K C0 P0 infinite."},
    {"/design/tf/closest/failed_checks",
     "Number of failing checks in the closest gain's full design verification (declared steps from rest, load steps "
     "and random runs, float64, linear plant, automatic run length), plus 1 for an unstable sampled loop; 1 when the "
     "simulation could not run."},
    {"/design/tf/closest/total_miss",
     "Sum over the failing checks of that verification of miss = (value - limit) / limit for limit > 0, value - limit "
     "for limit <= 0, +inf for a non-finite value; inf with an unstable sampled loop."},
    {"/design/tf/closest/worst_miss",
     "The largest miss (as total_miss) over the failing checks, worst_metric naming it; inf for an unstable sampled "
     "loop or an unrun simulation, 0 when every check passes. The closest K minimizes (worst, total) lexicographically "
     "on the search's lighter simulation (as locus/*/spec_miss), not on this one."},
    {"/design/tf/closest/worst_step",
     "The step (change of r) of the run holding the worst miss, a load step's size for a load step run, a random run's "
     "level; 0 when the worst is the sampled loop's instability or nothing misses."},
    {"/design/tf/constraints/*/intervals",
     "Sorted disjoint K intervals [lower, upper] within k_range where the named constraint holds: runs of passing "
     "points of the grid /design/tf/locus/*/K, each inner end refined by bisection in log K between the neighbouring "
     "failing and passing K (40 steps; 14 for the simulated effort constraint), keeping the passing end; a run "
     "reaching a grid end stops there."},
    {"/design/tf/k_range",
     "[k_min, k_max] of the searched gains: 1e-3 and 1e4 times 1 / |G_C(j wn_f) G_P(j wn_f)|, wn_f = "
     "/design/tf/prefilter/wn (times 1 when that modulus is not finite and positive); for fixed widened to include "
     "[0.1, 10]."},
    {"/design/tf/locus/*/K",
     "The grid gains K_i = k_min (k_max / k_min)^(i / M), i = 0..M, M = max(2, ceil(8 log10(k_max / k_min))) (8 per "
     "decade)."},
    {"/design/tf/locus/*/N",
     "Every solution N in (0, 1] of the continuous quasilinear gain equations at K (as "
     "/design/tf/at_K/effective_gain), ascending; empty when the linear loop (N = 1) is not Hurwitz at K, none exists "
     "or the solver failed."},
    {"/design/tf/locus/*/effective_gain", "K max(N) over the point's solutions; 0 without one."},
    {"/design/tf/locus/*/s_poles",
     "Roots of den_C den_P + K_e num_C num_P at the point's effective gain (the largest-N solution's S-poles), rad/s; "
     "empty without a solution."},
    {"/design/tf/locus/*/spec_miss",
     "Worst miss (as /design/tf/closest/worst_miss) of the search's simulation at K: the saturated sampled loop with "
     "the realized controller and pre-filter, float64, linear plant, declared steps and load steps, 2 plant sub-steps "
     "per sample, no random runs, automatic run length; nan where K is not stable (continuous N = 1 loop Hurwitz and "
     "sampled loop Schur), inf where the simulation failed."},
    {"/design/tf/locus/*/static_error", "|1 / (1 + K C0 P0)| at the point's K, 0 with a free integrator."},
    {"/design/tf/locus/*/truncation_indicator",
     "I0(K) = sigma_r / (|1/(K C0) + P0| min(max, -min)), sigma_r = max |declared step|, zero mean: 0 when P0 is "
     "infinite, 1/(K C0) = 0 when C0 is, inf when the denominator is 0; the truncation constraint asks I0 < 0.4."},
    {"/design/tf/meets_specs",
     "K intervals (the same grid and 14-step refinement as the simulated constraints) where the search's simulation "
     "(as locus/*/spec_miss) meets every spec; only stable K qualify. The choice prefers admissible K inside them."},
    {"/design/tf/prefilter/den",
     "Denominator of the implemented pre-filter F_d(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2), descending powers of s: "
     "[1, 2 zeta wn, wn^2] with /design/tf/prefilter/zeta and wn."},
    {"/design/tf/prefilter/num", "[wn^2]: the numerator of F_d(s) (unit DC gain)."},
    {"/design/tf/prefilter/omega_a",
     "The adjoint bandwidth of the pre-filter itself, sqrt(2) wn exp(-(sigma / wd) atan(wd / sigma)), sigma = zeta wn, "
     "wd = wn sqrt(1 - zeta^2) (sqrt(2) wn / e at zeta = 1), rad/s; the reference class uses "
     "/adjoint_bandwidth/omega_a of the untightened prototype instead."},
    {"/design/tf/prefilter/overshoot_pct",
     "100 exp(-zeta pi / sqrt(1 - zeta^2)) of F_d's own step response (0 for zeta = 1): 0.8 times specs.overshoot_pct "
     "when one is given."},
    {"/design/tf/prefilter/rise_time_s",
     "Exact 10-90 % rise time of F_d's step response, tau(zeta) / wn with tau found by bisection on the closed-form "
     "response at wn = 1, s."},
    {"/design/tf/prefilter/settling_time_s",
     "Exact 2 % settling time of F_d's step response (the last time |y - 1| = 0.02, from the closed form at wn = 1, "
     "divided by wn), s; 0.8 times the settling spec when it binds."},
    {"/design/tf/prefilter/wn",
     "wn = max(ts_n(zeta) / (0.8 ts*), tau(zeta) / (0.8 tr*)) over the given settling and rise time specs, ts_n and "
     "tau the exact 2 % settling and 10-90 % rise times at wn = 1 (not 4 / (zeta wn)), rad/s; binding names the "
     "larger."},
    {"/design/tf/prefilter/zeta",
     "zeta = -ln(OS) / sqrt(pi^2 + ln(OS)^2), OS = 0.8 specs.overshoot_pct / 100 (1 for a 0 % spec, 0.70710678 without "
     "one): the pre-filter's own step response gets the fraction 0.8 of each transient spec."},
    {"/design/tf/realization/anti_windup_gain",
     "L (one entry per state of C(z)) in x_c+ = .. + L (v - u): all 0 when anti_windup is none (no pole of C(z) with "
     "|z| >= 1 - 1e-9); self-conditioned L = Bk / Dk when |Dk| > 1e-12 max(1, ||Bk|| ||Ck||) and eig(Ak - L Ck) lie "
     "inside radius 0.98; else back-calculation placing every eig(Ak - L Ck) at exp(-w T), w = prewarp_frequency (0.1 "
     "/ T if that is 0)."},
    {"/design/tf/realization/anti_windup_poles_z",
     "eig(Ak - L Ck), the controller's state dynamics while saturated (self-conditioned: the zeros of C(z)); empty "
     "when anti_windup is none."},
    {"/design/tf/realization/controller_poles_z",
     "eig(Ak) of C(z), the Tustin image of K G_C: each pole p maps to (c + p) / (c - p), c = w_p / tan(w_p T / 2) (2 / "
     "T without prewarping)."},
    {"/design/tf/realization/prewarp_frequency",
     "w_p, rad/s, of the Tustin map s = c (z - 1) / (z + 1), c = w_p / tan(w_p T / 2): the loop's gain crossover "
     "/design/tf/at_K/crossover_frequency; 0 means plain Tustin, c = 2 / T (controller_method tustin)."},
    {"/design/tf/sos/controller/gain",
     "g of C(z) = g prod_k (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), the linear controller from e = r_f - y "
     "to u (Tustin of K G_C, without anti-windup): the ratio of the leading non-zero coefficients of its numerator and "
     "denominator in z; the constant itself when C has no state."},
    {"/design/tf/sos/controller/sections",
     "Rows [b0, b1, b2, a1, a2]: poles grouped as conjugate pairs or real poles two by two (by decreasing modulus), "
     "sections ordered by decreasing largest pole modulus, each with the nearest unused zero group; numerators start "
     "with 1 at their first non-zero coefficient, the relative degree in z entering as z^-1 factors; a lone real pole "
     "p gives a1 = -p, a2 = 0."},
    {"/design/tf/sos/prefilter/gain",
     "g of F_d(z), the ZOH sampling of the pre-filter from r to r_f, by the rule of /design/tf/sos/controller/gain."},
    {"/design/tf/sos/prefilter/sections",
     "Sections of F_d(z) as /design/tf/sos/controller/sections; for the second-order F_d one row [0, 1, b2, a1, a2]: "
     "one delay, its zero, its pole pair."},
    {"/existence/C0",
     "C0, the controller DC gain used by /existence/trackable_domain: for a tf or fixed design with a finite K > 0, K "
     "G_C(0) of the spec's controller (\"inf\"/\"-inf\" when G_C has an integrator, the sign of the limit); otherwise "
     "(servo, ADRC, PID) \"inf\", integral action. Dimension: input units per output unit."},
    {"/existence/largest_trackable_step/negative",
     "The most negative step any controller can track within e_ss*: y_lo / (1 - e_ss*), y_lo = min(P0 lo, P0 hi), P0 = "
     "/plant/dc_gain, lo, hi the deviation limits /spec/saturation, e_ss* = /existence/steady_state_error; \"-inf\" "
     "when P0 is infinite; output units, a deviation from y0; independent of C0."},
    {"/existence/largest_trackable_step/positive",
     "The largest positive step any controller can track within e_ss*: y_hi / (1 - e_ss*), y_hi = max(P0 lo, P0 hi) "
     "(hi P0 / (1 - e_ss*) for P0 > 0); \"inf\" when P0 is infinite; output units. A declared step beyond it (or below "
     "the negative one) makes exists false. When a plant.uncertainty gain corner fails, both bounds are that "
     "corner's."},
    {"/existence/steady_state_error",
     "e_ss*, the fraction of the step allowed as steady-state error in the bound: specs.steady_state_error when given "
     "and in [0, 1), else 0."},
    {"/existence/steady_state_inputs",
     "Per declared step r0 (reference.step.max, then reference.step.min, default -max): r0 / P0, the steady input "
     "holding y at r0 with no error, input units as a deviation from u0; 0 when P0 is infinite (free integrator), "
     "+-inf when P0 = 0. It ignores C0, unlike /existence/trackable_domain."},
    {"/existence/trackable_domain/hi",
     "Upper end of the steps r0 whose steady input r0 / (1/C0 + P0) stays within the limits: max(g lo, g hi) with g = "
     "1/C0 + P0 (1/C0 = 0 for C0 = inf), C0 = /existence/C0, P0 the nominal /plant/dc_gain; \"inf\" when P0 is "
     "infinite or C0 = 0; output units."},
    {"/existence/trackable_domain/lo",
     "Lower end of that domain: min(g lo, g hi), g = 1/C0 + P0 as in /existence/trackable_domain/hi; \"-inf\" when P0 "
     "is infinite or C0 = 0; output units."},
    {"/plant/dc_gain",
     "P0 = G_P(0) of /plant/numerator over /plant/denominator after cancelling common roots at s = 0 (a trailing "
     "coefficient within 256 eps of the largest counts as zero): \"inf\"/\"-inf\" for a free integrator (sign of lim "
     "s^k G_P(s)), 0 for an uncancelled zero at the origin; output units per input unit."},
    {"/plant/denominator",
     "Denominator coefficients of the plant transfer function the design uses, highest power of s first, leading zeros "
     "dropped: as given for a tf or zpk plant (expanded, not normalized), monic from the model's eigenvalues for an ss "
     "or linearized nonlinear plant; after removing a stable common factor with the numerator."},
    {"/plant/numerator",
     "Numerator coefficients of that transfer function, highest power of s first, leading zeros dropped (for an ss or "
     "nonlinear plant, leading coefficients within their rounding bound are set to 0); with /plant/denominator it is "
     "G_P(s) in output units per input unit."},
    {"/plant/operating_point/u0",
     "Absolute plant input at the operating point, input units: plant.operating_point.u0 when given, else the solved "
     "equilibrium input of a nonlinear plant, else 0. Every other u in the report is a deviation from it."},
    {"/plant/operating_point/u_max",
     "Absolute upper actuator limit the emitted C clamps its command to: actuator.range max when given (the design "
     "limit is then max - u0), else u0 + the deviation limit /spec/saturation/max; input units."},
    {"/plant/operating_point/u_min",
     "Absolute lower actuator limit the emitted C clamps to: actuator.range min when given, else u0 + "
     "/spec/saturation/min; input units."},
    {"/plant/operating_point/y0",
     "Absolute plant output at the operating point, output units: plant.operating_point.y0 when given, else the "
     "nonlinear plant's equilibrium output times its output_scale, else 0; y, r and the steps in the report are "
     "deviations from it."},
    {"/plant/order",
     "Number of states of the plant model the design uses: the denominator degree for a tf or zpk plant (after any "
     "cancellation), the state count of the model for an ss or linearized nonlinear plant."},
    {"/plant/poles",
     "Plant poles in rad/s as {re, im}: eigenvalues of the balanced state matrix for an ss plant, else roots of "
     "/plant/denominator (balanced companion matrix; exact zero trailing coefficients give exact 0); sorted by real "
     "part descending, then imaginary part descending."},
    {"/plant/zeros",
     "Roots of /plant/numerator in rad/s as {re, im}, same sorting as /plant/poles; empty for a constant numerator."},
    {"/quasilinear/monte_carlo/N_effective",
     "Fraction of the simulated samples (those of /quasilinear/monte_carlo/samples) with u inside the limits lo, hi, "
     "the simulated E[sat'(u)] to compare with the selected solution's N; sampled loop: lo < u < hi strictly; tf loop: "
     "1 - /quasilinear/monte_carlo/saturated_fraction, so u exactly at a limit counts as inside."},
    {"/quasilinear/monte_carlo/mu_e",
     "Mean of the tracking error e = r - y in the simulated saturated loop (output units, y a deviation from y0), over "
     "the samples after the burn-in; half_width_95 = t(0.975, 19) sd(b) / sqrt(20), b the 20 per-batch means of "
     "consecutive equal batches, t(0.975, 19) = 2.093."},
    {"/quasilinear/monte_carlo/mu_e/mean",
     "The point estimate: the mean of e over all samples after the burn-in (equal to the average of the 20 equal "
     "batches' means)."},
    {"/quasilinear/monte_carlo/mu_u",
     "Mean of the commanded, unsaturated controller output u (input units, a deviation from u0) in the simulated "
     "saturated loop, over the samples after the burn-in, against the selected solution's mu_u; half_width_95 from the "
     "20 batch means as /quasilinear/monte_carlo/mu_e."},
    {"/quasilinear/monte_carlo/mu_u/mean", "The point estimate: the mean of u over all samples after the burn-in."},
    {"/quasilinear/monte_carlo/samples",
     "Samples in the statistics, after the burn-in. Sampled loop: ceil(4000 tau / T) within [2000, 1000000], cut to a "
     "multiple of 20, tau = max(1/Omega_a, -T / ln rho), rho the largest closed-loop pole modulus; burn-in ceil(20 tau "
     "/ T). tf: 20 max(2, ceil(100 T_slow / h)), T_slow = 1 / min |Re| of the stable linear-loop poles (filter "
     "included), h = step_s; burn-in 50 T_slow."},
    {"/quasilinear/monte_carlo/saturated_fraction",
     "Fraction of the samples after the burn-in with the commanded u outside the limits (sampled loop: u <= lo or u >= "
     "hi; tf loop: u < lo or u > hi)."},
    {"/quasilinear/monte_carlo/seed",
     "Seed of the run's own Gaussian generator, fixed at 20261212 so the run is reproducible: std::mt19937_64, a "
     "uniform on [0, 1) from the top 53 bits of each draw, pairs (a, b) = 2 U - 1 by Marsaglia's polar method, a "
     "returned first and b next."},
    {"/quasilinear/monte_carlo/sigma_e",
     "Standard deviation of e = r - y in the simulated saturated loop (output units), over the samples after the "
     "burn-in, against the selected solution's sigma_e; half_width_95 = 2.093 sd(b) / sqrt(20), b the 20 per-batch "
     "sample standard deviations."},
    {"/quasilinear/monte_carlo/sigma_e/mean",
     "The point estimate: the sample standard deviation (n - 1) of e over all samples after the burn-in pooled, not "
     "the average of the 20 batch values."},
    {"/quasilinear/monte_carlo/sigma_u",
     "Std of u in the simulated saturated loop, v = sat(u), r = mu_r + sigma_r F_Omega_a w as "
     "/quasilinear/reference_class, float64; servo, ADRC, PID: the discrete controller on the ZOH plant, r sampled "
     "exactly, a sample per T; tf, fixed: u = K G_C (r - y) in continuous time, v held over exact steps h. "
     "half_width_95 = 2.093 sd(b) / sqrt(20), b the 20 batch stds."},
    {"/quasilinear/monte_carlo/sigma_u/mean",
     "The point estimate: the sample standard deviation (n - 1) of u over all samples after the burn-in pooled, input "
     "units, against the selected solution's sigma_u."},
    {"/quasilinear/monte_carlo/step_s",
     "Time between the simulated samples, s: the sample time T for the sampled loop; for the tf loop h = 0.02 / max "
     "|lambda| over the eigenvalues of the augmented loop (filter, controller, plant) open (N = 0) and closed (N = "
     "1)."},
    {"/quasilinear/reference_class/mean",
     "mu_r of the random reference class standing in for the steps; always 0 (a zero-mean class), output units."},
    {"/quasilinear/reference_class/sigma_r",
     "sigma_r of the reference class r = mu_r + sigma_r F_Omega w (w unit white noise, ||F_Omega||_2 = 1, Omega = "
     "/adjoint_bandwidth/omega_a): max |r0| over the declared steps (reference.step.max and min, min defaulting to "
     "-max), output units."},
    {"/quasilinear/root_locus/admissible_region/max_real_part",
     "-zeta wn of the prototype of /adjoint_bandwidth (rad/s): an S-pole is admissible iff Re s <= this and its "
     "damping -Re s / |s| >= /quasilinear/root_locus/admissible_region/min_damping (the design's test has a relative "
     "slack of 1e-9)."},
    {"/quasilinear/root_locus/admissible_region/min_damping",
     "zeta of the prototype of /adjoint_bandwidth (overshoot spec not tightened), the least damping -Re s / |s| of an "
     "admissible S-pole."},
    {"/quasilinear/root_locus/max_effective_gain",
     "The largest effective gain K_e the S-locus reaches on the design's K grid: max of K N(K) (N of the largest-N "
     "solution) over grid gains traced, i.e. between two consecutive grid K that both have a solution (or the first "
     "grid K); 0 when none. The K grid: log-spaced over [k_min, k_max], 8 per decade."},
    {"/quasilinear/root_locus/region_effective_gains",
     "Intervals [a, b] of K_e where every root of den_C den_P + K_e num_C num_P is admissible, as runs of a grid (0, "
     "600 log-spaced K_e from 1e-3 k_min to 10 max(k_max, 1e-2 k_min), the reached ends), only at K_e the S-locus "
     "reaches (see max_effective_gain); a, b are grid values, true ends within one step. Empty: never."},
    {"/quasilinear/root_locus/termination_gain",
     "K_e* = lim K N(K): the smallest positive g with g S(g) = sqrt(2/pi) alpha, S(g) = sigma_r ||F_Omega G_C / (1 + g "
     "G_C G_P)||_2, alpha = min(-lo, hi), searched on the stable intervals of g up to k_max (80 log-spaced points, "
     "Brent); \"inf\" when none up to k_max (locus reaches the zeros); \"nan\" for asymmetric limits or a failure."},
    {"/quasilinear/root_locus/termination_points",
     "S-poles at the termination gain: the roots of den_C den_P + K_e* num_C num_P in rad/s as {re, im}, in the root "
     "finder's order; empty when K_e* is not finite."},
    {"/quasilinear/root_locus/tracking_error_locus/permissible_error",
     "e_ss* |r0|, r0 = /quasilinear/root_locus/tracking_error_locus/reference_mean, e_ss* = specs.steady_state_error: "
     "the band |mu_e| <= this the locus is judged against, output units; absent without a steady-state spec."},
    {"/quasilinear/root_locus/tracking_error_locus/points",
     "Count of gains on the tracking-error locus mu_e(K) = mu_u(K) / (K C0) (of the largest-N solution, continuous "
     "loop): of max(2, ceil(6 log10(k_max/k_min)) + 1) log-spaced K over [k_min, k_max], those with a loop stable for "
     "some N in (0, 1] and a solution."},
    {"/quasilinear/root_locus/tracking_error_locus/reference_mean",
     "mu_r of the reference class the tracking-error locus is solved for: reference.step.max (the zero-mean design "
     "class gives mu_e = 0), output units."},
    {"/quasilinear/root_locus/tracking_error_locus/reference_sigma",
     "sigma_r of that class, the same as /quasilinear/reference_class/sigma_r, with bandwidth "
     "/adjoint_bandwidth/omega_a; output units."},
    {"/quasilinear/root_locus/truncation_gain",
     "K0 = min{K : I0(K) = 0.4}, I0(K) = sigma_r / (|1/(K C0) + P0| alpha) with C0 = G_C(0) of the spec's controller, "
     "alpha = min(-lo, hi): the smallest positive 1 / (C0 (+-sigma_r/(0.4 alpha) - P0)). Absent (truncation_note "
     "instead) when P0 or C0 is infinite, C0 = 0, or no such K is positive."},
    {"/quasilinear/root_locus/truncation_points",
     "S-poles at K0: the roots of den_C den_P + K0 N num_C num_P, N of the largest-N solution at K0, rad/s as {re, "
     "im}; empty without K0 or without a solution there."},
    {"/quasilinear/selected",
     "Index in /quasilinear/solutions of the solution the design uses: tf and fixed, the last (the largest N); servo, "
     "ADRC, PID, the one continued from the linear loop (the largest N, index 0). Absent without a solution."},
    {"/quasilinear/sigma_u_bound",
     "sqrt(2/pi) min(-lo, hi), input units (servo, ADRC, PID): with symmetric limits a non-zero root of N = erf(alpha "
     "N / (sqrt(2) sigma_u_lin)) exists iff /quasilinear/sigma_u_linear is below it."},
    {"/quasilinear/sigma_u_linear",
     "sigma_u of the sampled quasilinear loop at N = 1, the unsaturated linear loop (as "
     "/quasilinear/solutions/*/sigma_u), input units; \"inf\" when that loop is unstable. Servo, ADRC, PID only."},
    {"/quasilinear/solutions/*/N",
     "A root N in (0, 1] of N = F_N(sigma_u(N), mu_u) = Phi((hi - mu_u)/sigma_u) - Phi((lo - mu_u)/sigma_u); all found "
     "are listed. tf, fixed: continuous loop u = K G_C (r - y), v = N u + m, no pre-filter, ascending N. Servo, ADRC, "
     "PID: sampled float64 loop with the ZOH plant, descending N, bracketed on N = j/400, 60 bisections (none below "
     "1/400); at an N where the sampled loop is not stable (a pole with |z| >= 1 - 1e-12) F_N counts as 0, so the "
     "residual F_N - N is -N there."},
    {"/quasilinear/solutions/*/asymmetry",
     "A = P(u >= hi) - P(u <= lo) for u ~ Normal(mu_u, sigma_u^2), a fraction in (-1, 1), 0 for symmetric limits (tf "
     "and fixed only)."},
    {"/quasilinear/solutions/*/m",
     "The quasilinear bias m = M - N mu_u, M = E[sat(u)] for u ~ Normal(mu_u, sigma_u^2), input units (tf and fixed "
     "only); 0 for symmetric limits and zero means."},
    {"/quasilinear/solutions/*/mu_e",
     "mu_e = mu_u / (K C0), C0 = G_C(0), the mean tracking error of the solution; 0 when C0 is infinite; output units "
     "(tf and fixed only)."},
    {"/quasilinear/solutions/*/mu_u",
     "Mean of u at the solution, input units. tf, fixed: the root of the mean balance M(mu_u, sigma_u) + mu_u / (K C0 "
     "P0) = mu_r / P0 (a term with infinite C0 or P0 is 0; mu_u = 0 for symmetric limits); servo, ADRC, PID: the mu_u "
     "with E[sat(u)] = mu_r / P0 = 0 (integral action), written 0 when |mu_u| <= 1e-9 sigma_u."},
    {"/quasilinear/solutions/*/residual",
     "Residual of the gain equations at the solution (tf and fixed only): |N - F_N| for symmetric limits and zero "
     "means, else max(|N - F_N|, |M + mu_u / (K C0 P0) - mu_r / P0|) (the second in input units); solutions above "
     "1e-10 are dropped."},
    {"/quasilinear/solutions/*/sigma_e",
     "Stationary standard deviation of e = r - y at the solution, output units. tf, fixed: sigma_r ||F_Omega / (1 + N "
     "K G_C G_P)||_2 by a Lyapunov equation; servo, ADRC, PID: of e at the sample instants of the sampled loop, r the "
     "exact sample of the continuous reference."},
    {"/quasilinear/solutions/*/sigma_u",
     "Stationary standard deviation of u at the solution, input units. tf, fixed: sigma_r ||F_Omega K G_C / (1 + N K "
     "G_C G_P)||_2 from a continuous Lyapunov equation; servo, ADRC, PID: of u at the sample instants of the sampled "
     "loop with v = N u, F_Omega sampled exactly (Van Loan), by a discrete Lyapunov equation."},
    {"/quasilinear/srs",
     "Saturating random sensitivity sigma_e / sigma_r of the selected solution (a fraction), sigma_r = "
     "/quasilinear/reference_class/sigma_r; absent without a selected solution or with sigma_r = 0."},
    {"/quasilinear/truncation_indicator",
     "Amplitude truncation indicator at the chosen K (tf and fixed only): I0 = max(sigma_r / (g hi - mu_r), sigma_r / "
     "(g (-lo) + mu_r)), g = |1/(K C0) + P0| (1/(K C0) = 0 for C0 = inf), mu_r = 0, i.e. sigma_r / (g min(hi, -lo)); 0 "
     "when P0 is infinite, inf when a denominator is not positive; truncation small when I0 < 0.4."},
    {"/report_version",
     "The version of report.json's format: the value dsl-spec/report.schema.json requires of the reports it "
     "describes."},
    {"/verification/bumpless_start/first_u",
     "The commanded, unsaturated u of the bumpless-start run's first sample (t = 0), input units as a deviation from "
     "the operating-point input; the controller initialized at rest at the level should command the plant's rest input "
     "there (level / P0 for a linear plant, 0 with a free integrator). 0 when the run could not be simulated."},
    {"/verification/bumpless_start/hold/end_s",
     "As /verification/runs/*/hold/end_s, for the bumpless-start run: round(duration_s / T) T, s from its start."},
    {"/verification/bumpless_start/hold/peak_to_peak_u",
     "As /verification/runs/*/hold/peak_to_peak_u, over the bumpless-start run's hold."},
    {"/verification/bumpless_start/hold/peak_to_peak_y",
     "As /verification/runs/*/hold/peak_to_peak_y, over the bumpless-start run's hold."},
    {"/verification/bumpless_start/hold/period_s",
     "As /verification/runs/*/hold/period_s, over the bumpless-start run's hold."},
    {"/verification/bumpless_start/hold/start_s",
     "end_s / 2: the hold is the second half of the bumpless-start run, whose segment begins at t = 0."},
    {"/verification/bumpless_start/hold/u_tolerance",
     "As /verification/runs/*/hold/u_tolerance (the same for every run of a verification)."},
    {"/verification/bumpless_start/hold/y_tolerance",
     "0.25 e_ss |level|, output units, e_ss the spec's steady_state_error (0.01 when not given): the level stands for "
     "the step in /verification/runs/*/hold/y_tolerance."},
    {"/verification/bumpless_start/level",
     "The output the bumpless start holds, reference.step_max, relative to the nominal rest output (output units): the "
     "plant starts at rest at y0 + level, the controller is initialized at that measurement and r = y0 + level is held "
     "for one run length, in the verification's arithmetic. Only in the emitted loop's verification and its float64 "
     "reference; not_run when the plant has no rest state there."},
    {"/verification/bumpless_start/limit",
     "0.02 |level|, output units: the 2 % settling band of a step of the level's size. The start is met when "
     "peak_deviation <= limit and its hold passes."},
    {"/verification/bumpless_start/peak_deviation",
     "max |y - (y0 + level)| over the whole fine grid of the bumpless-start run (t = 0 to its end), y0 + level the "
     "plant's rest output, output units; inf when the run diverged or the plant's rest input at the level lies outside "
     "the limits."},
    {"/verification/command_resolution",
     "The step between neighbouring commands of the simulated arithmetic, input units: 2^-f for fixed point (q15, q31; "
     "f the fractional bits of u's format); 2^-23 max(|lo|, |hi|, |u_min|, |u_max|) for float32 (the deviation limits "
     "and the absolute ones); 2^-52 times the same for a float64 C that adds an operating point; 0 for the design's "
     "float64 update. The hold's dither allowance."},
    {"/verification/disturbance/bandwidth",
     "Omega_d of the random load, rad/s, the spec's disturbance.bandwidth: d = mu_d + sigma_d (F w), F the unit-H2 "
     "third-order Butterworth coloring filter at Omega_d and w unit white noise, sampled exactly at every plant "
     "sub-step (T / sub_steps), held over it, started from its stationary distribution."},
    {"/verification/disturbance/final_deviation",
     "Mean of y - y0 over the fine-grid points with t >= 0.9 t_end (the last 10 % of the random load run of "
     "/verification/disturbance/peak_deviation), signed, output units."},
    {"/verification/disturbance/limit_usage",
     "As /verification/runs/*/limit_usage, over every sample of the random load run of "
     "/verification/disturbance/peak_deviation."},
    {"/verification/disturbance/max_abs_u",
     "As /verification/runs/*/max_abs_u, over every sample of the random load run of "
     "/verification/disturbance/peak_deviation (t = 0 on)."},
    {"/verification/disturbance/max_u",
     "Largest commanded u over every sample of the random load run of /verification/disturbance/peak_deviation, input "
     "units (deviation)."},
    {"/verification/disturbance/mean",
     "mu_d, the mean of the random load, input units (the spec's disturbance.mean), added to the plant input with the "
     "coloured part."},
    {"/verification/disturbance/min_u",
     "Least commanded u over every sample of the random load run of /verification/disturbance/peak_deviation, input "
     "units (deviation)."},
    {"/verification/disturbance/peak_deviation",
     "max |y - y0| over every fine-grid point of the random load run, output units: loop at rest at the operating "
     "point, r = y0 held, the spec's random load added to the plant input from t = 0 for one run length, no sensor "
     "noise, in the verification's arithmetic. Present in the emitted loop's verification and its float64 reference "
     "when the spec declares a random disturbance."},
    {"/verification/disturbance/peak_time_s",
     "Time of the first fine-grid point where |y - y0| reaches peak_deviation, s from the start of the random load run "
     "of /verification/disturbance/peak_deviation (the load acts from t = 0)."},
    {"/verification/disturbance/rms_deviation",
     "sqrt(mean of (y - y0)^2) over every fine-grid point of the random load run of "
     "/verification/disturbance/peak_deviation, t = 0 included, nothing discarded for settling; output units."},
    {"/verification/disturbance/saturated_fraction",
     "Fraction of all samples of the random load run of /verification/disturbance/peak_deviation with u outside [lo, "
     "hi] of the limits (deviations)."},
    {"/verification/disturbance/seed",
     "20261212, the seed of the random load's generator (mt19937_64, standard normal deviates by Marsaglia's polar "
     "method): the run is reproducible. The random runs' load uses the same seed."},
    {"/verification/disturbance/sigma",
     "sigma_d, the standard deviation of the random load, input units (the spec's disturbance.sigma); the coloured "
     "part, started stationary and sampled exactly, has variance sigma_d^2 at every sub-step."},
    {"/verification/disturbance/step",
     "For a step load (kind step): d = step at the plant input from t = 0 on, input units. Absent for a random load, "
     "the only kind the compiler runs here."},
    {"/verification/effort/effort_margin_achieved",
     "1 - peak_limit_usage: the fraction of the limits the runs left unused (negative when u went beyond a limit)."},
    {"/verification/effort/effort_margin_required",
     "The spec's controller.effort_margin, or 0 when the nonlinear model was verified (there the verdict needs only u "
     "inside the limits). The inactive intent needs peak_limit_usage <= 1 - this; written as the spec's value also for "
     "the boost intent, which does not check it."},
    {"/verification/effort/peak_limit_usage",
     "max limit_usage (as /verification/runs/*/limit_usage) over the step runs from rest (the ladder and the operating "
     "levels, not the transition) and the load step runs of the verdict's verification, in its arithmetic; 0 without "
     "such runs."},
    {"/verification/load_steps/*/checks/*/limit",
     "As /verification/runs/*/checks/*/limit, for a load step run: peak_deviation against "
     "specs.disturbance.peak_deviation (output units), recovery_time_s against specs.disturbance.recovery_time_s (s), "
     "and with the inactive intent saturated_fraction against 0 and limit_usage against 1 - effort_margin. A diverged "
     "run keeps only the first two, with value inf."},
    {"/verification/load_steps/*/checks/*/margin",
     "limit - value, the value being this load step run's own figure of the metric's name; >= 0 passes, -inf for an "
     "infinite value."},
    {"/verification/load_steps/*/level",
     "The output the loop holds, relative to the nominal rest output, output units: r steps to y0 + level at t = 0. "
     "For each load step of the spec the levels 0, reference.step_max and step_min (default -step_max); 0 only without "
     "a step reference."},
    {"/verification/load_steps/*/size",
     "The spec's load step, input units: d = size is added to the plant input (v + d) from start_s to the end of the "
     "run, on the sub-step grid."},
    {"/verification/load_steps/*/start_s",
     "When d steps, s from the start of the run: the spec's time_s rounded to a sample, round(time_s / T) T; without "
     "one, 0 at level 0 and one run length, max(1, round(duration_s / T)) T, at another level. The run's figures are "
     "timed from it; the run lasts start_s + duration_s."},
    {"/verification/nonlinear/largest_passing_steps/negative/evaluations",
     "Number of probe runs of the negative search (a count, at most 12). largest_passing_steps is absent when a search "
     "bound is not finite or the two do not straddle 0."},
    {"/verification/nonlinear/largest_passing_steps/negative/largest_passing",
     "As positive/largest_passing for negative steps (signed, < 0, output units): bisection on |step| between 1e-3 B "
     "and B, B = max(lower end of P0 [min, max], -10 |reference.step.min|) (default step.min -step.max); B when B "
     "passes, 0 when 1e-3 B fails."},
    {"/verification/nonlinear/largest_passing_steps/negative/smallest_failing",
     "Negative step of smallest magnitude seen to fail (signed, output units); \"-inf\" when B passes, 1e-3 B when "
     "that fails."},
    {"/verification/nonlinear/largest_passing_steps/positive/evaluations",
     "Number of probe runs made for the positive search, the probes of B and 1e-3 B included (a count, at most 12)."},
    {"/verification/nonlinear/largest_passing_steps/positive/largest_passing",
     "Largest step of r (output units, > 0) seen to pass: bisection of |step| between 1e-3 B and B, B = min(upper end "
     "of P0 [min, max], 10 reference.step.max), to a bracket within 2 % or 12 probes; B if B passes, 0 if 1e-3 B "
     "fails. A probe: that step from rest on the nonlinear equations, float64 controller, with the load step runs, "
     "meeting every spec at effort margin 0."},
    {"/verification/nonlinear/largest_passing_steps/positive/smallest_failing",
     "Smallest positive step seen to fail: the upper end of the bracket of largest_passing (output units); \"inf\" "
     "when B itself passes, 1e-3 B when that fails."},
    {"/verification/operating_range/points/*/level",
     "The equilibrium output of the nonlinear equations at the point (output_scale times the solved y), minus the "
     "nominal operating point's output: output units, the from of the step runs from rest there."},
    {"/verification/operating_range/points/*/limit_usage",
     "max limit_usage (as /verification/runs/*/limit_usage) over the point's step runs; null when the verification has "
     "no run from its level."},
    {"/verification/operating_range/points/*/overshoot_pct",
     "max overshoot_pct over the point's step runs (from rest at its level; at level 0 the nominal step runs); null "
     "when the verification has no run from its level."},
    {"/verification/operating_range/points/*/rest_input",
     "The input that holds the nonlinear plant at rest at the point (the solved equilibrium), absolute input units, "
     "not a deviation; it lies strictly inside the actuator's absolute limits."},
    {"/verification/operating_range/points/*/rise_time_s",
     "max rise_time_s over the point's step runs; inf if one never rises, null when the verification has no run from "
     "its level."},
    {"/verification/operating_range/points/*/settling_time_s",
     "max settling_time_s over the point's step runs; inf if one ends outside its band, null when the verification has "
     "no run from its level."},
    {"/verification/operating_range/points/*/tightest_check/ratio",
     "max over the checks of the point's step runs of value / limit for a positive limit; a check with limit 0 counts "
     "0 when met and inf when missed, a NaN ratio inf. Above 1 a check is missed; the object is null when the runs "
     "have no check."},
    {"/verification/operating_range/points/*/value",
     "The value of the operating-point variable (plant.uncertainty.operating_point, named by "
     "/verification/operating_range/name, in that variable's units) at this point. One entry per operating point of "
     "plant.uncertainty.operating_point: the corners lo, then hi, then 3 seeded samples of the range in draw order, "
     "each with the worst figures of the verdict's verification's step runs from rest there (kind step, from equal to "
     "its level)."},
    {"/verification/operating_range/range",
     "[lo, hi] of the operating-point variable named by operating_range.name, in its units, as the spec gives them; "
     "the corners of points."},
    {"/verification/operating_range/samples_seed",
     "20261212: the samples are value_i = lo + (hi - lo) (s_i >> 11) 2^-53, s_i the i-th of 3 splitmix64 outputs from "
     "this state (the same draws as the gain range's samples)."},
    {"/verification/operating_range/worst_point/tightest_check/ratio",
     "The worst point's own points/*/tightest_check/ratio (not replaced by inf when that point was chosen for missing "
     "a spec)."},
    {"/verification/operating_range/worst_point/value",
     "The operating-point variable's value at the worst point. The point with the largest tightest_check.ratio, a "
     "point whose runs fail (or that has none) counting as inf, the first on ties: its value and its tightest_check, "
     "copied from points."},
    {"/verification/random_inputs/load/bandwidth",
     "Omega in rad/s of the unit-H2 third-order Butterworth filter F_Omega colouring the random load (the spec's "
     "value)."},
    {"/verification/random_inputs/load/mean",
     "mu_d, input units: the constant part of the random load d = mu_d + sigma_d (F_Omega w) added to the command at "
     "the plant input."},
    {"/verification/random_inputs/load/seed",
     "Seed (20261212) of the mt19937_64 generator, normal deviates by Marsaglia's polar method, driving the load in "
     "every random run (the same realization at every level and plant); the filter starts from its stationary "
     "distribution."},
    {"/verification/random_inputs/load/sigma",
     "sigma_d, input units: the stationary standard deviation of the load's random part, sampled exactly (Van Loan) at "
     "each plant sub-step T / sub_steps and held over it."},
    {"/verification/random_inputs/noise/bandwidth",
     "Omega in rad/s of the Butterworth filter F_Omega colouring the sensor noise, sampled exactly at T; null: white, "
     "independent samples at T."},
    {"/verification/random_inputs/noise/seed",
     "Seed (20261213) of the sensor noise's generator (mt19937_64, Marsaglia's polar method), the same in every random "
     "run."},
    {"/verification/random_inputs/noise/sigma",
     "sigma_n, output units: standard deviation of the noise added to each sample of the measurement the controller "
     "reads (the recorded y is the plant's output without it)."},
    {"/verification/random_inputs/predicted/*/level",
     "The level r holds, output units relative to the operating point: 0, reference.step.max and reference.step.min "
     "(default -step.max), only 0 without a step reference; the levels of the random runs."},
    {"/verification/random_inputs/predicted/*/linear/N", "Always 1: the loop without saturation (v = u)."},
    {"/verification/random_inputs/predicted/*/linear/mu_u",
     "The target mean input, input units (deviation from u0): level / P0 - mu_d, or -mu_d when P0 is infinite or 0."},
    {"/verification/random_inputs/predicted/*/linear/saturated_fraction",
     "P(u outside [min, max]) for u ~ Normal(mu_u, sigma_u^2) of this row: Phi((min - mu_u)/sigma_u) + 1 - Phi((max - "
     "mu_u)/sigma_u); 1 when sigma_u is not finite (the unsaturated loop diverges); for sigma_u = 0, 1 when mu_u is "
     "outside the limits, else 0. Not 1 - N here (N = 1)."},
    {"/verification/random_inputs/predicted/*/linear/sigma_u",
     "Stationary std of u (input units) at the samples of the sampled loop with v = N u, N = 1 here: float64, nominal "
     "linear model, the design's controller, load filter over 10 sub-steps, noise filter, computation delay; sigma_u^2 "
     "= c_u P c_u' + Dy^2 sigma_n^2 (white noise), P from a discrete Lyapunov equation; inf when unstable."},
    {"/verification/random_inputs/predicted/*/linear/sigma_y",
     "sqrt(c_y P c_y'): stationary standard deviation of the plant output y at the samples (no sensor noise in it), "
     "output units, same loop as linear/sigma_u; inf when unstable."},
    {"/verification/random_inputs/predicted/*/principal/N",
     "N of the first (largest-N) entry of solutions, the solution continued from the linear loop; 0 when there is "
     "none."},
    {"/verification/random_inputs/predicted/*/principal/mu_u",
     "mu_u of the principal solution (input units); 0 when there is none."},
    {"/verification/random_inputs/predicted/*/principal/saturated_fraction",
     "saturated_fraction of the principal solution; 1 when there is none."},
    {"/verification/random_inputs/predicted/*/principal/sigma_u",
     "sigma_u of the principal solution (input units); inf when there is none."},
    {"/verification/random_inputs/predicted/*/principal/sigma_y",
     "sigma_y of the principal solution (output units); inf when there is none."},
    {"/verification/random_inputs/predicted/*/solutions/*/N",
     "A root of g(N) = F_N(sigma_u(N), mu_u(N)) - N, F_N = Phi(b) - Phi(a) of the saturation: sign changes of g on the "
     "grid N = j/400, j = 400 .. 1, each refined by 60 bisections; descending N; a root below 1/400 is missed. g = -N "
     "where sigma_u or mu_u is not finite."},
    {"/verification/random_inputs/predicted/*/solutions/*/mu_u",
     "The mean balance: mu_u (input units, deviation from u0) with E[sat(u)] = M(mu_u, sigma_u) = level / P0 - mu_d "
     "(-mu_d when P0 is infinite or 0), by bisection."},
    {"/verification/random_inputs/predicted/*/solutions/*/saturated_fraction",
     "1 - F_N(sigma_u, mu_u) = P(u outside [min, max]) for u ~ Normal(mu_u, sigma_u^2); equals 1 - N to the "
     "bisection's accuracy."},
    {"/verification/random_inputs/predicted/*/solutions/*/sigma_u",
     "sigma_u(N) of the loop with v = N u at this N, as predicted/*/linear/sigma_u (input units)."},
    {"/verification/random_inputs/predicted/*/solutions/*/sigma_y",
     "sigma_y(N), output units, as predicted/*/linear/sigma_y at this N; the simulated counterpart is the random run's "
     "RMS of y - level."},
    {"/verification/random_runs/*/checks/*/limit",
     "As /verification/runs/*/checks/*/limit, for a random run: sigma_u against specs.noise.sigma_u, or sigma_u_pct / "
     "100 (hi - lo) / 2 with the deviation limits (input units); sigma_y against specs.disturbance.sigma_y (output "
     "units), only with a random load."},
    {"/verification/random_runs/*/checks/*/margin",
     "limit - value, the value being the run's sigma_u.value or sigma_y.value (the estimate itself, its half-width "
     "ignored); >= 0 passes, -inf after a diverged run."},
    {"/verification/random_runs/*/level",
     "The output r steps to at t = 0 (y0 + level), relative to the nominal rest output, output units: 0, then "
     "reference.step_max and step_min (default -step_max) of a step reference."},
    {"/verification/random_runs/*/samples",
     "Number of samples after settle_s in the statistics: 20 floor(n / 20) of the n = min(100000, max(20000, ceil(2000 "
     "tau / T))) simulated, tau = max(T, -T / ln max|pole|, 2 / Omega of coloured sensor noise, 2 / Omega_d of the "
     "load); n itself after a diverged run."},
    {"/verification/random_runs/*/settle_s",
     "The settling excluded from the statistics: one run length, max(1, round(duration_s / T)) T, s; the run lasts "
     "settle_s + samples T."},
    {"/verification/recovery/band",
     "0.02 reference.step.max, output units: a run recovers when it stays finite and every fine-grid y of its last 10 "
     "% satisfies |y - y0| <= band, y0 the operating point. recovery is present only for a plant that is not "
     "asymptotically stable, once the shipped loop is verified."},
    {"/verification/recovery/initial_deviation/negative/largest_recovered",
     "As positive/largest_recovered with the plant at rest at y0 - deviation; a magnitude (>= 0, output units)."},
    {"/verification/recovery/initial_deviation/negative/smallest_failed",
     "Upper end of the negative bracket, a magnitude (output units); \"inf\" or 1e-6 step.max as for positive."},
    {"/verification/recovery/initial_deviation/positive/largest_recovered",
     "Largest deviation (output units) such that the plant released from rest at y0 + deviation (its rest input "
     "strictly inside the limits, else a failure), controller initialized at y0 with r = y0, recovers within run_s: "
     "geometric bisection (14) between 1e-6 and 1e3 reference.step.max; 0 when the smallest fails."},
    {"/verification/recovery/initial_deviation/positive/smallest_failed",
     "Upper end of that bracket (output units); \"inf\" when 1e3 step.max recovers, 1e-6 step.max when that fails."},
    {"/verification/recovery/pulses/*/duration_s",
     "Pulse length, s: T, 10 T, and round(tau / T) T when tau > 10 T, tau the slowest time constant of the sampled "
     "design loop (-T / ln max|pole|) and of the reference class (1 / bandwidth); on the sub-step grid."},
    {"/verification/recovery/pulses/*/largest_recovered",
     "Largest positive load pulse d (input units) at the plant input, from rest at the operating point, the loop "
     "recovers from: geometric bisection (14 halvings of log size) between 1e-6 and 1e3 times max - min of the limits; "
     "0 when 1e-6 (max - min) fails."},
    {"/verification/recovery/pulses/*/smallest_failed",
     "Upper end of that bracket, input units: the smallest size seen to fail; \"inf\" when 1e3 (max - min) recovers, "
     "1e-6 (max - min) when that fails."},
    {"/verification/recovery/run_s",
     "Seconds each run lasts after the upset (after a pulse ends): the verification's run length; shipped controller "
     "in the emitted arithmetic, 10 plant sub-steps per sample, the spec's computation delay."},
    {"/verification/runs/*/checks/*/limit",
     "The requirement as applied: the spec's bound for overshoot_pct, settling_time_s, rise_time_s and "
     "steady_state_error when given; with the inactive intent, for steps from rest (not the transition), 0 for "
     "saturated_fraction and 1 - effort_margin for limit_usage, effort_margin the spec's, 0 in a verification on the "
     "nonlinear equations."},
    {"/verification/runs/*/checks/*/margin",
     "limit - value, the value being the run's own figure of the metric's name (met when value <= limit, so >= 0 "
     "passes); -inf for an infinite value, nan for an undefined one."},
    {"/verification/runs/*/from",
     "The level r steps from, relative to the nominal rest output, output units: 0 for a step from rest at the "
     "operating point; the point's level (operating_range/points/*/level) for a step from rest at an operating point; "
     "reference.step_min (default -step_max) for the transition, where r = y0 + from is held from t = 0 until "
     "step_time_s."},
    {"/verification/runs/*/hold/end_s",
     "End of the hold: the end of the run, the last fine-grid time K T, K = round(duration_s / T) samples (2 "
     "round(duration_s / T) for the transition), s from the start of the run."},
    {"/verification/runs/*/hold/peak_to_peak_u",
     "max u - min u over the samples t_k in [start_s, end_s] of the commanded, unsaturated u, input units, in the "
     "verification's arithmetic."},
    {"/verification/runs/*/hold/peak_to_peak_y",
     "max y - min y over the fine-grid points (every plant sub-step) in [start_s, end_s], output units."},
    {"/verification/runs/*/hold/period_s",
     "Mean spacing of u's upward crossings of its mean over the hold (mean over the samples t_k >= start_s): a "
     "crossing each time u rises above mean + b after being below mean - b, b = command_resolution + 0.5e-9 (hi - lo); "
     "(t_last - t_first) / (crossings - 1), s; null with fewer than 2 crossings."},
    {"/verification/runs/*/hold/start_s",
     "Start of the hold, the second half of the run's segment: t_b + (end_s - t_b) / 2, t_b = step_time_s (0 for a "
     "step from rest), s from the start of the run."},
    {"/verification/runs/*/hold/u_tolerance",
     "2 command_resolution + 1e-9 (hi - lo) + 0.01 (hi - lo), input units, hi and lo the controller's limits "
     "(deviations): a limit cycle passes when peak_to_peak_u stays within it (and peak_to_peak_y within y_tolerance)."},
    {"/verification/runs/*/hold/y_tolerance",
     "0.25 e_ss |step|, output units, e_ss the spec's steady_state_error (0.01 when not given): the hold fails when y "
     "moves by more than this peak to peak over its second half (the last quarter of the segment), or over the whole "
     "hold with a limit cycle; only the emitted loop's verification and its float64 reference fail a run for it."},
    {"/verification/runs/*/step",
     "The change of r, output units: a step of the ladder (step_max, step_max / 10, the smallest step, step_min, "
     "step_min / 10, -smallest, those under the smallest and repeats left out) in the emitted loop's runs and their "
     "float64 reference, the extremes step_max and step_min elsewhere; step_max and step_min from an operating level; "
     "to - from for the transition."},
    {"/verification/runs/*/step_time_s",
     "When r steps, s from the start of the run: 0 for a step from rest; for the transition one run length, max(1, "
     "round(duration_s / T)) T. The run's figures are timed from it."},
    {"/verification/runs/*/to",
     "from + step: the level r ends at, relative to the nominal rest output, output units (reference.step_max for the "
     "transition)."},
    {"/verification/sampled_loop/closed_loop_poles_z",
     "Eigenvalues {re, im} (z-plane) of [[Ad + Bd Dy Cd, Bd Cc], [(By + Bv Dy) Cd, Ac + Bv Cc]]: the nominal linear "
     "plant (linearization for a nonlinear one) ZOH-sampled at T, plus one input-delay state with a computation delay, "
     "and the design's float64 controller; r = 0, v = u."},
    {"/verification/sampled_loop/delay_margin_s",
     "min over gain_crossovers/*/delay_margin_s, s; inf for a stable loop without a gain crossover, nan for an "
     "unstable loop."},
    {"/verification/sampled_loop/delay_margin_samples",
     "delay_margin_s / T, T the controller's sample time: a number of samples, not rounded."},
    {"/verification/sampled_loop/disk_margin/alpha",
     "Balanced disk margin alpha = min over w of 2 |1 + L| / |1 - L| = 1 / max |(S - Tc) / 2|, S = 1 / (1 + L), Tc = L "
     "/ (1 + L), grid minimum refined by golden section: stable for every loop factor (1 + d/2) / (1 - d/2), |d| < "
     "alpha; nan when the loop is unstable."},
    {"/verification/sampled_loop/disk_margin/gain_margin_lower_db",
     "20 log10((2 - alpha) / (2 + alpha)) dB (< 0): gain decrease alone the disk guarantees; -inf when alpha >= 2, nan "
     "when unstable."},
    {"/verification/sampled_loop/disk_margin/gain_margin_upper_db",
     "20 log10((2 + alpha) / (2 - alpha)) dB (> 0): gain increase alone the disk guarantees; inf when alpha >= 2, nan "
     "when unstable."},
    {"/verification/sampled_loop/disk_margin/phase_margin_deg",
     "2 atan(alpha / 2) in deg: phase change alone, either sign, the disk guarantees; nan when unstable."},
    {"/verification/sampled_loop/disk_margin/w_rad_s", "w (rad/s) where that minimum is; nan when unstable."},
    {"/verification/sampled_loop/gain_crossover_rad_s",
     "w (rad/s) of the gain crossover that sets phase_margin_deg (the lowest such w on a tie); nan when there is "
     "none."},
    {"/verification/sampled_loop/gain_crossovers/*/delay_margin_s",
     "Added delay in s whose phase lag w tau brings arg L to -180 deg at this crossover: PM / w with PM in rad (PM + 2 "
     "pi when PM < 0); nan when the loop is unstable."},
    {"/verification/sampled_loop/gain_crossovers/*/phase_margin_deg",
     "180 + arg L at this crossover in deg, wrapped to (-180, 180]; > 0 when arg L is above -180 deg there."},
    {"/verification/sampled_loop/gain_crossovers/*/w_rad_s",
     "Frequency w in rad/s with |L(e^(j w T))| = 1, L = -K P: each sign change of |L| - 1 between neighbouring points "
     "of the 4000-point grid, refined by 60 bisections of log |L|; increasing w."},
    {"/verification/sampled_loop/gain_margin_db",
     "Least phase_crossovers/*/gain_margin_db above 0 dB (upper gain margin, a gain increase); inf when none."},
    {"/verification/sampled_loop/lower_gain_margin_db",
     "Largest phase_crossovers/*/gain_margin_db at or below 0 dB: the gain decrease that destabilizes a conditionally "
     "stable loop (e.g. an unstable plant); -inf when none."},
    {"/verification/sampled_loop/lower_phase_crossover_rad_s",
     "w (rad/s) of the phase crossover that sets lower_gain_margin_db; nan when none."},
    {"/verification/sampled_loop/max_pole_modulus",
     "max |z| over closed_loop_poles_z (0 without states); the loop is stable when it is < 1."},
    {"/verification/sampled_loop/modulus_margin",
     "min over w of |1 + L| = 1 / max |S|, S = 1 / (1 + L) at the plant input: least grid value refined by golden "
     "section between its neighbours; computed for an unstable loop too."},
    {"/verification/sampled_loop/modulus_margin_rad_s", "w (rad/s) where |1 + L| is least."},
    {"/verification/sampled_loop/nyquist_rad_s",
     "pi / T in rad/s, T the controller's sample time in s: the top of the frequency grid, which starts at 1e-5 pi / "
     "T."},
    {"/verification/sampled_loop/phase_crossover_rad_s",
     "w (rad/s) of the phase crossover that sets gain_margin_db; nan when none."},
    {"/verification/sampled_loop/phase_crossovers/*/gain_margin_db",
     "-20 log10 |L| at that crossing, dB: > 0 the gain increase that brings L to -1, <= 0 a gain decrease that does."},
    {"/verification/sampled_loop/phase_crossovers/*/w_rad_s",
     "w in rad/s where L crosses the negative real axis: a sign change of Im L between grid points with Re L < 0 at "
     "either (not in the last interval), refined by 60 bisections and kept when Re L < 0 there; also pi / T when Re "
     "L(-1) < 0; increasing w."},
    {"/verification/sampled_loop/phase_margin_deg",
     "min over gain_crossovers/*/phase_margin_deg, deg, computed for an unstable loop too; inf without a gain "
     "crossover."},
    {"/verification/simulation/duration_s",
     "The run length of conventions.run_lengths, s, from the design's float64 sampled loop and the specs; each run has "
     "round(duration_s / T) samples. The emitted loop's verifications reuse the design's value, so every verification "
     "of a report has the same."},
    {"/verification/simulation/sub_steps",
     "10: plant sub-steps per sample, T / sub_steps apart, over which the plant input is held; the fine grid of the "
     "step, load and hold figures is the plant output after each sub-step, t = 0 included. A linear plant advances "
     "each sub-step by its exact zero-order-hold transition (matrix exponential of its realization over T / "
     "sub_steps); a nonlinear one by Dormand-Prince 5(4) with relative tolerance 1e-9 and absolute 1e-12, the input "
     "held."},
    {"/verification/uncertain_plants/gain_samples_seed",
     "20261212: initial state of the splitmix64 stream drawing the 3 sample gains, k = lo + (hi - lo) (x >> 11) 2^-53 "
     "for successive outputs x, in draw order."},
    {"/verification/uncertain_plants/plants/*/gain",
     "k of the plant k G (numerator, C and D scaled; operating point unchanged): 1 for the nominal row, then the "
     "corners lo, hi of plant.uncertainty.gain (one equal to 1 skipped), then the 3 seeded samples in [lo, hi)."},
    {"/verification/uncertain_plants/plants/*/limit_usage",
     "Largest limit_usage over this plant's step runs from rest (not the transition) and its load step runs; 0 when "
     "none."},
    {"/verification/uncertain_plants/plants/*/load_peak_deviation",
     "Largest peak_deviation (output units) over this plant's load step runs; absent without load steps."},
    {"/verification/uncertain_plants/plants/*/load_recovery_time_s",
     "Largest recovery_time_s (s; inf when a run ends outside the band) over this plant's load step runs; absent "
     "without load steps."},
    {"/verification/uncertain_plants/plants/*/max_abs_u",
     "Largest max_abs_u (input units) over this plant's step runs from rest (not the transition) and its load step "
     "runs."},
    {"/verification/uncertain_plants/plants/*/overshoot_pct",
     "Largest overshoot_pct over this plant's step runs: for the emitted arithmetic the step ladder, the transition "
     "and the operating levels; for the float64 design loop the two extreme steps from rest; the nominal row is the "
     "verdict's verification."},
    {"/verification/uncertain_plants/plants/*/random_sigma_u",
     "Largest sigma_u value (the estimate, not its half-width; input units) over this plant's random runs; absent "
     "without random inputs."},
    {"/verification/uncertain_plants/plants/*/random_sigma_y",
     "Largest sigma_y value (output units) over this plant's random runs; absent without random inputs."},
    {"/verification/uncertain_plants/plants/*/rise_time_s",
     "Largest rise_time_s (s) over the same runs as plants/*/overshoot_pct."},
    {"/verification/uncertain_plants/plants/*/saturated_fraction",
     "Largest saturated_fraction over this plant's step runs from rest (not the transition) and its load step runs."},
    {"/verification/uncertain_plants/plants/*/settling_time_s",
     "Largest settling_time_s (s) over the same runs as plants/*/overshoot_pct."},
    {"/verification/uncertain_plants/plants/*/steady_state_error",
     "Largest steady_state_error (a fraction of the step) over the same runs as plants/*/overshoot_pct."},
    {"/verification/uncertain_plants/plants/*/tightest_check/ratio",
     "max over every check of this plant's step, load step and random runs of value / limit (limit > 0); a check with "
     "limit <= 0 counts 0 if met, inf if not; nan counts inf. > 1: a check fails. tightest_check is null without "
     "checks."},
    {"/verification/uncertain_plants/worst_plant/gain",
     "gain of the row with the largest tightest_check ratio, a row that misses the specs with ratio <= 1 ranking as "
     "inf; first row on a tie."},
    {"/verification/uncertain_plants/worst_plant/tightest_check/ratio",
     "That row's plants/*/tightest_check/ratio as written (not the inf used for ranking)."},
    {"/verification/word_length/needed_word_bits", "word_bits + extra_bits of the first signal (largest y_bound)."},
    {"/verification/word_length/needed_y_resolution",
     "0.25 e_ss |r_s|, output units: e_ss = specs.steady_state_error (0.01 without one), r_s = reference.step.smallest "
     "(default reference.step.max / 100)."},
    {"/verification/word_length/signals/*/extra_bits",
     "ceil(log2(y_bound / needed_y_resolution)) when y_bound > needed_y_resolution, 99 when y_bound is inf, else 0."},
    {"/verification/word_length/signals/*/gain_to_y",
     "sum over k >= 0 of |c A^k b|: the l1 gain from a unit error injected at the signal to y at the samples, in the "
     "unsaturated sampled loop (r = 0, v = u) of the ZOH plant and the emitted coefficients; b per signal: y [Bd Dy; "
     "By + Bv Dy], r [Bd Dr; Br + Bv Dr], u [Bd; Bv], a state a unit vector; inf when the loop's spectral radius >= 1 "
     "- 1e-9, or when the sum overflows or has not converged after 10^6 terms."},
    {"/verification/word_length/signals/*/lsb",
     "2^-f, f the signal's fraction bits in the emitted fixed-point format, in the signal's units (y, r output units; "
     "u input units; a state its own)."},
    {"/verification/word_length/signals/*/y_bound",
     "gain_to_y lsb / 2, output units: the largest deviation of y that rounding this signal to nearest at every sample "
     "can cause; signals in decreasing y_bound."},
    {"/verification/word_length/word_bits",
     "Bits of the fixed-point word of the spec's numeric type (16 for q15, 32 for q31); word_length is present only "
     "when the fixed-point shipped loop misses specs the float64 update meets."},
};

}  // namespace

const nlohmann::json& FieldDefinitions() {
  static const nlohmann::json fields = [] {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [pattern, text] : kFields) out[std::string(pattern)] = std::string(text);
    return out;
  }();
  return fields;
}

}  // namespace qlcc::report
