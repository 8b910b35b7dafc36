/* The fmi2CallbackLogger of the master: formats the FMU's printf-style
   message and hands it to the Rust sink with the component environment. */
#include <stdarg.h>
#include <stdio.h>

typedef void (*fmu_master_sink)(void *env, const char *instance, int status,
                                const char *category, const char *message);

static fmu_master_sink SINK = 0;

void fmu_master_set_sink(fmu_master_sink sink) { SINK = sink; }

void fmu_master_logger(void *env, const char *instance, int status,
                       const char *category, const char *format, ...) {
    char buffer[8192];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format ? format : "", args);
    va_end(args);
    if (SINK) {
        SINK(env, instance, status, category, buffer);
    }
}
