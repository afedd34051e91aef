/* The host's fmi2CallbackLogger. Like fmpy and fmi-rs, it runs the FMU's message through
 * vsnprintf (so a message passed in the format position with a '%' in it shows up here), then
 * hands the formatted text to the Rust side (src/logger.rs) together with the componentEnvironment. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* The start of every componentEnvironment this host passes; mirrored by src/logger.rs. */
typedef struct fmu_host_environment fmu_host_environment;
struct fmu_host_environment {
    unsigned long long magic;
    void (*sink)(const fmu_host_environment *env, const char *instance_name, int status,
                 const char *category, const char *text, int length);
};

#define FMU_HOST_MAGIC 0x464d55686f73746cULL /* "FMUhostl" */
/* fmpy formats into a buffer of this size; longer messages are cut. */
#define FMU_HOST_BUFFER 2048

void fmu_host_logger(void *component_environment, const char *instance_name, int status,
                     const char *category, const char *message, ...) {
    const fmu_host_environment *env = component_environment;
    /* An FMU that passes back anything but the environment it was given would make a real master
     * dereference garbage: stop loudly instead of guessing. */
    if (env == NULL || env->magic != FMU_HOST_MAGIC) {
        fprintf(stderr, "fmu-host: the FMU called the logger with a componentEnvironment (%p) "
                        "that is not the one given to fmi2Instantiate\n", component_environment);
        abort();
    }
    char text[FMU_HOST_BUFFER];
    int length = -1;
    if (message != NULL) {
        va_list args;
        va_start(args, message);
        length = vsnprintf(text, sizeof text, message, args);
        va_end(args);
    }
    if (length < 0) {
        text[0] = '\0';
    }
    env->sink(env, instance_name, status, category, text, length);
}
