/* What every native FMI 2.0 glue (the suspension's and the road's) needs of FMI 2.0's conventions
   (fmi2_conventions.c): the local path of the resource location a master passes to fmi2Instantiate, and
   messages escaped for the master's printf-style logger. */
#ifndef FOSUSP_FMI2_CONVENTIONS_H
#define FOSUSP_FMI2_CONVENTIONS_H

#include <stddef.h>

/* The local path of a file URI (file:///p, file:/p, file://localhost/p; on Windows file:///C:/p gives C:/p),
   every %XX escape decoded, in a new string the caller frees.  NULL for another scheme or host, a malformed
   escape or an escaped NUL (%00), or when memory runs out. */
char *file_uri_path(const char *uri);

/* text with '%' written as "%%" and '#' as "##" into out (size bytes, cut if longer, always terminated): FMI 2.0
   loggers format the message as printf does, and '#' is FMI 2.0's escape character for variable names. */
void escape_log_message(const char *text, char *out, size_t size);

#endif
