#include "err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int tv_err_set(tv_err *e, int code, const char *fmt, ...)
{
    if (!e || e->code != 0) return code;
    e->code = code;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return code;
}

void tv_err_prefix(tv_err *e, const char *fmt, ...)
{
    if (!e || e->code == 0) return;
    char pre[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(pre, sizeof pre, fmt, ap);
    va_end(ap);
    size_t lp = strlen(pre), lm = strlen(e->msg);
    if (lp + lm + 1 > sizeof e->msg) lm = sizeof e->msg - lp - 1; /* keep the start of both */
    memmove(e->msg + lp, e->msg, lm);
    memcpy(e->msg, pre, lp);
    e->msg[lp + lm] = '\0';
}

void tv_err_clear(tv_err *e)
{
    if (!e) return;
    e->code = 0;
    e->msg[0] = '\0';
}

const char *tv_err_name(int code)
{
    switch (code) {
    case TV_OK: return "ok";
    case TV_EINPUT: return "bad input";
    case TV_ESOLVER: return "solver failure";
    case TV_ENOMEM: return "out of memory";
    case TV_EIO: return "file error";
    case TV_EUNREACHABLE: return "unreachable";
    case TV_ECONVERGE: return "no steady state";
    case TV_EINTERRUPT: return "interrupted";
    default: return "internal error";
    }
}
