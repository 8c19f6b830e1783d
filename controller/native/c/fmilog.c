/* A logger for FMI 2.0 instances with one routing per instance, and no state of its own.
 *
 * fmi2CallbackLogger is variadic, which a Python callback cannot be. The host gives each
 * instance, as its componentEnvironment, a pointer to an rc_log_route naming its own sink
 * (a non-variadic function); rc_fmi2_log formats the message and hands it to that sink.
 * A process-wide proxy (one saved logger for every instance) sends every instance's
 * messages to the last one registered, and to a freed callback once that instance is gone:
 * here nothing is shared between instances. */

#include <stdarg.h>
#include <stdio.h>

#ifndef RC_API
#define RC_API __attribute__((visibility("default")))
#endif

#define RC_LOG_MESSAGE 4096

typedef void (*rc_log_sink)(void *user, const char *instance, int status,
                            const char *category, const char *message);

typedef struct rc_log_route {
    rc_log_sink sink;
    void *user;
} rc_log_route;

RC_API void rc_fmi2_log(void *environment, const char *instance, int status,
                        const char *category, const char *message, ...)
{
    const rc_log_route *route = (const rc_log_route *)environment;
    char text[RC_LOG_MESSAGE];
    va_list args;
    if (route == NULL || route->sink == NULL)
        return;
    text[0] = '\0';
    if (message != NULL) {
        va_start(args, message);
        vsnprintf(text, sizeof text, message, args);
        va_end(args);
    }
    route->sink(route->user, instance, status, category, text);
}
