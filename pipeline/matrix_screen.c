/* matrix_screen: what a screening survey (`model: {kind: harmonic}`, harmscreen.h) cannot hold.
 *
 * The frequency-domain method solves a steady state at a given mean speed, at the throttle that
 * balances the propeller there, on a linear model.  Whatever needs anything else is refused at its
 * place in the file (not skipped: a certification engineer who wrote a case into the matrix is
 * told why it cannot run, rather than finding it missing from the dossier):
 *   axes.throttles     a free-speed case: its speed is an outcome of the nonlinear balance;
 *   misfires           a cylinder not firing: the linearisation is about the even-firing orbit
 *                      (and 33.43(d) needs the time-domain survey's misfire sweep);
 *   transients         a throttle movement is not a steady state;
 *   cases[i]           with throttle, transient, misfire or a model of its own;
 *   sensitivity        the study's variations belong to the time-domain survey;
 *   measurements       the rig comparison is against the time-domain spectra;
 *   record_cycles, model.integrator / rtol / samples_per_rev: integration settings the harmonic
 *                      method has no use for (they would enter the case hash and change nothing). */
#include "matrix_int.h"

#include <stdio.h>

#define WHY "a harmonic (frequency-domain screening) survey computes steady cases at a given speed only"

static void refuse(cfg_doc *d, const cfg_node *n, const char *path, const char *what)
{
    char got[48] = "";
    if (cfg_is_seq(n)) snprintf(got, sizeof got, " (got %d entries)", cfg_seq_len(n));
    else if (cfg_scalar(n)) snprintf(got, sizeof got, " (got %.30s)", cfg_scalar(n));
    cfg_errorf(d, n, path, "%s: %s; run it in a time-domain survey (kind: flexible or full)%s", WHY,
               what, got);
}

void mx_screen_model_check(cfg_doc *d, const cfg_node *model)
{
    static const char *const keys[] = {"integrator", "rtol", "samples_per_rev", NULL};
    for (int i = 0; keys[i]; i++) {
        cfg_node *n = cfg_get(d, model, keys[i]);
        if (!n) continue;
        char kp[64];
        snprintf(kp, sizeof kp, "model.%s", keys[i]);
        cfg_errorf(d, n, kp,
                   "the harmonic method integrates nothing: a time-domain setting has no use here "
                   "(got %s)", cfg_scalar(n) ? cfg_scalar(n) : "a value");
    }
}

void mx_screen_check(cfg_doc *d, const cfg_node *root)
{
    cfg_node *n;
    if ((n = cfg_get(d, root, "record_cycles")))
        cfg_errorf(d, n, "record_cycles",
                   "the harmonic method records no cycles: a time-domain setting has no use here "
                   "(got %s)", cfg_scalar(n) ? cfg_scalar(n) : "a value");
    cfg_node *ax = cfg_get(d, root, "axes");
    if ((n = cfg_get(d, ax, "throttles")) && !(cfg_is_seq(n) && cfg_seq_len(n) == 0))
        refuse(d, n, "axes.throttles",
               "a free-speed throttle case has its speed set by the nonlinear balance");
    if ((n = cfg_get(d, root, "misfires")))
        refuse(d, n, "misfires",
               "a misfiring cylinder breaks the even-firing orbit the model is linearised about");
    if ((n = cfg_get(d, root, "transients")))
        refuse(d, n, "transients", "a throttle transient is not a steady state");
    if ((n = cfg_get(d, root, "sensitivity")))
        refuse(d, n, "sensitivity", "the sensitivity study varies the time-domain survey");
    if ((n = cfg_get(d, root, "measurements")))
        refuse(d, n, "measurements",
               "rig captures are compared with the time-domain cases' spectra");
    cfg_node *cs = cfg_get(d, root, "cases");
    for (int i = 0; cs && cfg_is_seq(cs) && i < cfg_seq_len(cs); i++) {
        cfg_node *e = cfg_seq_at(d, cs, i);
        static const char *const keys[] = {"throttle", "transient", "misfire", "model", "modes",
                                           "rtol", "record_cycles", NULL};
        static const char *const what[] = {
            "a free-speed throttle case has its speed set by the nonlinear balance",
            "a throttle transient is not a steady state",
            "a misfiring cylinder breaks the even-firing orbit the model is linearised about",
            "a case's own model would be a time-domain case in a screening survey",
            "a case's own model would be a time-domain case in a screening survey",
            "an integration setting", "an integration setting"};
        for (int k = 0; keys[k]; k++) {
            if (!(n = cfg_get(d, e, keys[k]))) continue;
            char kp[80];
            snprintf(kp, sizeof kp, "cases[%d].%s", i, keys[k]);
            refuse(d, n, kp, what[k]);
        }
    }
}
