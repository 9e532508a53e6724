/* tv_err: the error object a computation carries (no globals, so each parallel case reports its own).
 *
 * Functions return 0 on success or one of the negative TV_E* codes; the human message, with context
 * and units, is in the tv_err the caller passed (it may be NULL when the caller does not care).
 * tv_err_set never overwrites an error that is already set: the first, innermost cause wins, and
 * callers add context with tv_err_prefix. */
#ifndef TV_ERR_H
#define TV_ERR_H

#include <stddef.h>

enum {
    TV_OK = 0,
    TV_EINPUT = -1,       /* bad input: impossible geometry, out-of-range value */
    TV_ESOLVER = -2,      /* integrator or eigen/root solver failure, non-finite state */
    TV_ENOMEM = -3,       /* allocation failed */
    TV_EIO = -4,          /* file system: cannot read/write (pipeline only) */
    TV_EUNREACHABLE = -5, /* operating point outside what the engine can reach */
    TV_ECONVERGE = -6,    /* steady state not reached within the allowed time */
    TV_EINTERRUPT = -7,   /* stopped by a signal/the user */
    TV_EINTERNAL = -8     /* a bug: should not happen */
};

#define TV_ERR_MSG 2048

typedef struct tv_err {
    int code;            /* 0 while no error has been set */
    char msg[TV_ERR_MSG];
} tv_err;

/* Set the error (if e is non-NULL and not already set); returns code so that callers can write
 * `return tv_err_set(err, TV_EINPUT, "...")`. */
int tv_err_set(tv_err *e, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* Prepend context ("while building the crankshaft: ") to an error already set; no-op otherwise. */
void tv_err_prefix(tv_err *e, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void tv_err_clear(tv_err *e);
/* Short name of a code ("bad input", "solver failure", ...). */
const char *tv_err_name(int code);

#endif
