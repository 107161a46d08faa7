/* The variadic fmi2CallbackLogger of the tests (stable Rust cannot define a variadic
   function). It formats the message and hands text and raw format to Rust. */
#include <stdarg.h>
#include <stdio.h>

extern void fmi2_conformance_sink(void *env, const char *instance_name, unsigned int status,
                                  const char *category, const char *format, const char *text);

void fmi2_conformance_logger(void *env, const char *instance_name, unsigned int status,
                             const char *category, const char *message, ...) {
    char text[8192];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    fmi2_conformance_sink(env, instance_name, status, category, message, text);
}
