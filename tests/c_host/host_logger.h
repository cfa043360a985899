/* The FMI 2.0 logger of the C hosts: every message to stderr as "[instance status N] text". */
#ifndef HOST_LOGGER_H
#define HOST_LOGGER_H

#include <stdarg.h>
#include <stdio.h>

#include "fmi2FunctionTypes.h"

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    (void)env; (void)category;
    va_start(args, message);
    fprintf(stderr, "[%s status %d] ", instance ? instance : "?", (int)status);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

#endif
