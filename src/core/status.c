/* SPDX-License-Identifier: MIT */
/* Status codes: their names and default messages, generated from GP_STATUS_LIST. */
#include "internal.h"

#define GP_STATUS_NAME_ENTRY(name, text) #name,
#define GP_STATUS_TEXT_ENTRY(name, text) text,

static const char *const status_names[] = {GP_STATUS_LIST(GP_STATUS_NAME_ENTRY)};
static const char *const status_texts[] = {GP_STATUS_LIST(GP_STATUS_TEXT_ENTRY)};

_Static_assert(sizeof(status_names) / sizeof(status_names[0]) == GP_STATUS_COUNT,
               "one name per status code");
_Static_assert(sizeof(status_texts) / sizeof(status_texts[0]) == GP_STATUS_COUNT,
               "one message per status code");

const char *
gp_status_name(gp_status status)
{
    if (status < 0 || status >= GP_STATUS_COUNT)
        return "GP_ERR_UNKNOWN";
    return status_names[status];
}

const char *
gp_status_message(gp_status status)
{
    if (status < 0 || status >= GP_STATUS_COUNT)
        return "unknown status";
    return status_texts[status];
}

int
gp_version(void)
{
    return GP_VERSION_NUMBER;
}

const char *
gp_version_string(void)
{
    return GP_VERSION_STRING;
}
