/* The local path of the resource location an FMI 2.0 master passes to fmi2Instantiate, for the native FMUs'
   glues (file_uri.c). */
#ifndef FOSUSP_FILE_URI_H
#define FOSUSP_FILE_URI_H

/* The local path of a file URI (file:///p, file:/p, file://localhost/p; on Windows file:///C:/p gives C:/p),
   every %XX escape decoded, in a new string the caller frees.  NULL for another scheme or host, a malformed
   escape or an escaped NUL (%00), or when memory runs out. */
char *file_uri_path(const char *uri);

#endif
