/* FMI 2.0's conventions for the native glues (fmi2_conventions.h).  The resource location is decoded in full
   (every %XX: non-ASCII letters, '%' and '#' in folder names), where pythonfmu's wrapper decodes %20 only. */
#include <stdlib.h>
#include <string.h>

#include "fmi2_conventions.h"

static int hex_digit(char c)
{
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
}

char *file_uri_path(const char *uri)
{
    const char *path;
    char *out;
    size_t j = 0;
    if (uri == NULL)
        return NULL;
    if (strncmp(uri, "file://localhost/", 17) == 0)
        path = uri + 16;
    else if (strncmp(uri, "file:///", 8) == 0)
        path = uri + 7;
    else if (strncmp(uri, "file:/", 6) == 0 && uri[6] != '/')
        path = uri + 5;
    else
        return NULL;
#ifdef _WIN32
    if (path[0] == '/' && path[1] != '\0' && path[2] == ':')
        path++;
#endif
    out = malloc(strlen(path) + 1);
    if (out == NULL)
        return NULL;
    for (; *path != '\0'; path++) {
        if (*path == '%') {
            int high = hex_digit(path[1]), low = high < 0 ? -1 : hex_digit(path[2]);
            if (high < 0 || low < 0 || (high == 0 && low == 0)) {
                free(out);
                return NULL;
            }
            out[j++] = (char)(high * 16 + low);
            path += 2;
        } else {
            out[j++] = *path;
        }
    }
    out[j] = '\0';
    return out;
}

void escape_log_message(const char *text, char *out, size_t size)
{
    size_t i, j = 0;
    for (i = 0; text[i] != '\0' && j + 2 < size; i++) {
        if (text[i] == '%' || text[i] == '#')
            out[j++] = text[i];
        out[j++] = text[i];
    }
    out[j] = '\0';
}
