/* The FMI 2.0 logger an instance of this crate is given (fmi2CallbackFunctions.logger, FMI 2.0.4
 * section 2.1.5). It is variadic, which stable Rust cannot define: this shim formats the
 * message with vsnprintf, bounded by FMI_IMPORT_MAX_MESSAGE bytes (the rest cut and flagged),
 * and hands the text to fmi_import_fmi2_message (src/fmi2.rs) with the environment pointer the
 * instance was made with. */

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FMI_IMPORT_MAX_MESSAGE 65536

/* fmi2Status is a C enum: an int on every platform FMI 2.0 names */
extern void fmi_import_fmi2_message(void *environment, int status, const char *category,
                                    const char *text, size_t len, int truncated);

void fmi_import_fmi2_logger(void *environment, const char *instance_name, int status,
                            const char *category, const char *message, ...) {
    char small[1024];
    va_list args;
    int need;
    size_t size;
    char *big;
    (void)instance_name; /* the environment names the instance */
    if (message == NULL) {
        fmi_import_fmi2_message(environment, status, category, "", 0, 0);
        return;
    }
    va_start(args, message);
    need = vsnprintf(small, sizeof small, message, args);
    va_end(args);
    if (need < 0) {
        /* an encoding error: the format as it is, bounded */
        size = strlen(message);
        fmi_import_fmi2_message(environment, status, category, message,
                                size < FMI_IMPORT_MAX_MESSAGE ? size : FMI_IMPORT_MAX_MESSAGE,
                                size > FMI_IMPORT_MAX_MESSAGE);
        return;
    }
    if ((size_t)need < sizeof small) {
        fmi_import_fmi2_message(environment, status, category, small, (size_t)need, 0);
        return;
    }
    size = (size_t)need < FMI_IMPORT_MAX_MESSAGE ? (size_t)need + 1 : FMI_IMPORT_MAX_MESSAGE + 1;
    big = malloc(size);
    if (big == NULL) {
        fmi_import_fmi2_message(environment, status, category, small, sizeof small - 1, 1);
        return;
    }
    va_start(args, message);
    vsnprintf(big, size, message, args);
    va_end(args);
    fmi_import_fmi2_message(environment, status, category, big, size - 1,
                            (size_t)need > FMI_IMPORT_MAX_MESSAGE);
    free(big);
}
