/* io_json.c - the JSON layer under the host's file formats (see io_json.h). */
#include "io/io_json.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parsing, with the error's line and column ---------------------------- */

/* True if the text ends inside a string or an open object / array: the
 * likely story of a parse error is then a truncated file, whatever token
 * cJSON stopped at. */
static bool ends_inside_document(const char *text, size_t len)
{
    size_t k;
    long depth = 0;
    bool in_string = false;
    for (k = 0; k < len; k++) {
        char ch = text[k];
        if (in_string) {
            if (ch == '\\') {
                k++;
            } else if (ch == '"') {
                in_string = false;
            }
        } else if (ch == '"') {
            in_string = true;
        } else if (ch == '{' || ch == '[') {
            depth++;
        } else if (ch == '}' || ch == ']') {
            depth--;
        }
    }
    return in_string || depth > 0;
}

/* Offset of the first byte that does not belong to well-formed UTF-8
 * (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF),
 * or len when all of it is.  JSON text is UTF-8 (RFC 8259 section 8.1);
 * cJSON copies whatever bytes it is given into its strings. */
static size_t utf8_invalid_at(const char *text, size_t len)
{
    size_t k = 0;
    while (k < len) {
        unsigned char b = (unsigned char)text[k];
        unsigned char lo = 0x80, hi = 0xbf; /* the range of the second byte */
        size_t n, j;
        if (b < 0x80) {
            k++;
            continue;
        }
        if (b >= 0xc2 && b <= 0xdf) {
            n = 1;
        } else if (b >= 0xe0 && b <= 0xef) {
            n = 2;
            lo = b == 0xe0 ? 0xa0 : 0x80; /* overlong below U+0800 */
            hi = b == 0xed ? 0x9f : 0xbf; /* U+D800..DFFF are surrogates */
        } else if (b >= 0xf0 && b <= 0xf4) {
            n = 3;
            lo = b == 0xf0 ? 0x90 : 0x80; /* overlong below U+10000 */
            hi = b == 0xf4 ? 0x8f : 0xbf; /* above U+10FFFF */
        } else {
            return k; /* a continuation byte, 0xc0/0xc1 (overlong) or 0xf5.. */
        }
        for (j = 1; j <= n; j++) {
            unsigned char c = k + j < len ? (unsigned char)text[k + j] : 0;
            if (c < (j == 1 ? lo : 0x80) || c > (j == 1 ? hi : 0xbf)) {
                return k;
            }
        }
        k += n + 1;
    }
    return len;
}

/* Offset of the first \u0000 escape inside a string, or len.  cJSON
 * decodes it into a NUL that silently ends the C string it returns
 * ("small\u0000-5" would read as "small"); no field of ours may hold one. */
static size_t escaped_nul_at(const char *text, size_t len)
{
    size_t k;
    bool in_string = false;
    for (k = 0; k < len; k++) {
        if (!in_string) {
            in_string = text[k] == '"';
        } else if (text[k] == '"') {
            in_string = false;
        } else if (text[k] == '\\') {
            if (k + 5 < len && text[k + 1] == 'u' && memcmp(text + k + 2, "0000", 4) == 0) {
                return k;
            }
            k++; /* the escaped character, whatever it is */
        }
    }
    return len;
}

/* line:column (both from 1) of byte offset pos. */
static void line_col(const char *text, size_t pos, unsigned long *line, unsigned long *col)
{
    size_t k;
    *line = 1;
    *col = 1;
    for (k = 0; k < pos; k++) {
        if (text[k] == '\n') {
            (*line)++;
            *col = 1;
        } else {
            (*col)++;
        }
    }
}


cJSON *io_json_parse(const char *text, size_t len, const char *source, const char *what,
                     char *err, size_t err_len)
{
    const char *end = NULL;
    char *copy;
    cJSON *root;
    size_t k;

    /* cJSON reads C strings: a NUL inside would silently end the text. */
    k = strnlen(text, len);
    if (k < len) {
        unsigned long line, col;
        line_col(text, k, &line, &col);
        io_set_err(err, err_len, "%s:%lu:%lu: NUL byte: not a text file", source, line, col);
        return NULL;
    }
    k = utf8_invalid_at(text, len);
    if (k < len) {
        unsigned long line, col;
        line_col(text, k, &line, &col);
        io_set_err(err, err_len, "%s:%lu:%lu: byte 0x%02x is not valid UTF-8 (JSON text must be UTF-8)",
                   source, line, col, (unsigned)(unsigned char)text[k]);
        return NULL;
    }
    k = escaped_nul_at(text, len);
    if (k < len) {
        unsigned long line, col;
        line_col(text, k, &line, &col);
        io_set_err(err, err_len, "%s:%lu:%lu: \\u0000 in a string: a NUL character is not allowed "
                   "(it would cut the string short)", source, line, col);
        return NULL;
    }
    for (k = 0; k < len && (text[k] == ' ' || text[k] == '\n' || text[k] == '\r' || text[k] == '\t');
         k++) {
    }
    if (k == len) {
        io_set_err(err, err_len, "%s: empty file, not %s", source, what);
        return NULL;
    }
    copy = malloc(len + 1);
    if (copy == NULL) {
        io_set_err(err, err_len, "%s: out of memory", source);
        return NULL;
    }
    memcpy(copy, text, len);
    copy[len] = '\0';
    /* Length len + 1 and require_null_terminated: text after the document
     * is an error too. */
    root = cJSON_ParseWithLengthOpts(copy, len + 1, &end, 1);
    if (root == NULL) {
        size_t pos = end != NULL && end >= copy ? (size_t)(end - copy) : 0;
        unsigned long line, col;
        if (pos > len) {
            pos = len;
        }
        if (ends_inside_document(copy, len)) {
            pos = len;
        }
        line_col(copy, pos, &line, &col);
        if (pos >= len) {
            io_set_err(err, err_len, "%s:%lu:%lu: not valid JSON: unexpected end of file (truncated?)",
                       source, line, col);
        } else {
            char near[24];
            size_t n;
            for (n = 0; n + 1 < sizeof near && pos + n < len && copy[pos + n] != '\n'; n++) {
                unsigned char ch = (unsigned char)copy[pos + n];
                near[n] = (char)((ch >= 0x20 && ch < 0x7f) ? ch : '?');
            }
            near[n] = '\0';
            io_set_err(err, err_len, "%s:%lu:%lu: not valid JSON near \"%s\"", source, line, col, near);
        }
    }
    free(copy);
    return root;
}

/* ---- typed getters -------------------------------------------------------- */

int io_json_fail(const io_json_ctx_t *c, const char *where, const char *fmt, ...)
{
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (where[0] != '\0') {
        io_set_err(c->err, c->err_len, "%s: %s: %s", c->source, where, msg);
    } else {
        io_set_err(c->err, c->err_len, "%s: %s", c->source, msg);
    }
    return -1;
}

const char *io_json_type_name(const cJSON *v)
{
    if (cJSON_IsNumber(v)) {
        return "a number";
    }
    if (cJSON_IsString(v)) {
        return "a string";
    }
    if (cJSON_IsObject(v)) {
        return "an object";
    }
    if (cJSON_IsArray(v)) {
        return "an array";
    }
    if (cJSON_IsBool(v)) {
        return "a boolean";
    }
    if (cJSON_IsNull(v)) {
        return "null";
    }
    return "an invalid value";
}

/* Every member of obj must be one of the allowed keys, each at most once:
 * a misspelt field is an error, not silently ignored. */
int io_json_check_keys(const io_json_ctx_t *c, const char *where, const cJSON *obj,
                      const char *const *allowed, size_t n_allowed)
{
    const cJSON *m;
    for (m = obj->child; m != NULL; m = m->next) {
        const cJSON *prev;
        size_t k;
        bool known = false;
        for (k = 0; k < n_allowed; k++) {
            if (m->string != NULL && strcmp(m->string, allowed[k]) == 0) {
                known = true;
                break;
            }
        }
        if (!known) {
            return io_json_fail(c, where, "unknown field \"%.40s\"", m->string != NULL ? m->string : "");
        }
        for (prev = obj->child; prev != m; prev = prev->next) {
            if (strcmp(prev->string, m->string) == 0) {
                return io_json_fail(c, where, "field \"%s\" appears twice", m->string);
            }
        }
    }
    return 0;
}

const cJSON *io_json_field(const io_json_ctx_t *c, const char *where, const cJSON *obj,
                              const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (v == NULL) {
        io_json_fail(c, where, "missing field \"%s\"", key);
    }
    return v;
}

/* An integral number in lo..hi (both within +-2^53). */
int io_json_int(const io_json_ctx_t *c, const char *where, const cJSON *obj, const char *key,
                   double lo, double hi, double *out)
{
    const cJSON *v = io_json_field(c, where, obj, key);
    double d;
    *out = 0; /* defined on failure too */
    if (v == NULL) {
        return -1;
    }
    if (!cJSON_IsNumber(v)) {
        return io_json_fail(c, where, "\"%s\" must be an integer, not %s", key, io_json_type_name(v));
    }
    d = v->valuedouble;
    if (isinf(d)) {
        return io_json_fail(c, where, "\"%s\" out of range %.0f..%.0f", key, lo, hi);
    }
    if (isnan(d) || d != floor(d)) {
        return io_json_fail(c, where, "\"%s\" must be an integer, not %.17g", key, d);
    }
    if (d < lo || d > hi) {
        return io_json_fail(c, where, "\"%s\" = %.17g out of range %.0f..%.0f", key, d, lo, hi);
    }
    *out = d;
    return 0;
}

int io_json_u8(const io_json_ctx_t *c, const char *where, const cJSON *obj, const char *key,
                  uint8_t *out)
{
    double d;
    if (io_json_int(c, where, obj, key, 0, UINT8_MAX, &d) != 0) {
        return -1;
    }
    *out = (uint8_t)d;
    return 0;
}

int io_json_i16(const io_json_ctx_t *c, const char *where, const cJSON *obj, const char *key,
                   int16_t *out)
{
    double d;
    if (io_json_int(c, where, obj, key, INT16_MIN, INT16_MAX, &d) != 0) {
        return -1;
    }
    *out = (int16_t)d;
    return 0;
}

const char *io_json_string(const io_json_ctx_t *c, const char *where, const cJSON *obj,
                              const char *key)
{
    const cJSON *v = io_json_field(c, where, obj, key);
    if (v == NULL) {
        return NULL;
    }
    if (!cJSON_IsString(v) || v->valuestring == NULL) {
        io_json_fail(c, where, "\"%s\" must be a string, not %s", key, io_json_type_name(v));
        return NULL;
    }
    return v->valuestring;
}

/* An array of exactly n items. */
const cJSON *io_json_array(const io_json_ctx_t *c, const char *where, const cJSON *obj,
                              const char *key, int n, const char *what, const char *limit_name)
{
    const cJSON *v = io_json_field(c, where, obj, key);
    int size;
    if (v == NULL) {
        return NULL;
    }
    if (!cJSON_IsArray(v)) {
        io_json_fail(c, where, "\"%s\" must be an array, not %s", key, io_json_type_name(v));
        return NULL;
    }
    size = cJSON_GetArraySize(v);
    if (size != n) {
        io_json_fail(c, where, "\"%s\" has %d %s, this build has %s = %d", key, size, what, limit_name, n);
        return NULL;
    }
    return v;
}

int io_json_need_object(const io_json_ctx_t *c, const char *where, const cJSON *v)
{
    if (!cJSON_IsObject(v)) {
        return io_json_fail(c, where, "must be an object, not %s", io_json_type_name(v));
    }
    return 0;
}

/* ---- printing --------------------------------------------------------------- */

static void sb_indent(io_strbuf_t *sb, int n)
{
    static const char spaces[] = "                                ";
    while (n > 0) {
        int k = n < 32 ? n : 32;
        io_strbuf_putn(sb, spaces, (size_t)k);
        n -= k;
    }
}

/* JSON string: quotes, backslashes and control characters escaped, other
 * bytes (UTF-8 included) as they are. */
void io_json_put_string(io_strbuf_t *sb, const char *s)
{
    io_strbuf_putn(sb, "\"", 1);
    for (; *s != '\0'; s++) {
        unsigned char c = (unsigned char)*s;
        switch (c) {
        case '"':
            io_strbuf_puts(sb, "\\\"");
            break;
        case '\\':
            io_strbuf_puts(sb, "\\\\");
            break;
        case '\n':
            io_strbuf_puts(sb, "\\n");
            break;
        case '\t':
            io_strbuf_puts(sb, "\\t");
            break;
        case '\r':
            io_strbuf_puts(sb, "\\r");
            break;
        default:
            if (c < 0x20) {
                io_strbuf_printf(sb, "\\u%04x", c);
            } else {
                io_strbuf_putn(sb, s, 1);
            }
            break;
        }
    }
    io_strbuf_putn(sb, "\"", 1);
}

/* The shortest decimal form that reads back as the same double; integers
 * without a fraction.  Non-finite values have no JSON form: null. */
void io_json_put_number(io_strbuf_t *sb, double v)
{
    char tmp[40];
    int prec;
    if (!isfinite(v)) {
        io_strbuf_puts(sb, "null");
        return;
    }
    if (v == floor(v) && fabs(v) < 1e15) {
        snprintf(tmp, sizeof tmp, "%.0f", v);
        io_strbuf_puts(sb, tmp);
        return;
    }
    for (prec = 15; prec < 17; prec++) {
        snprintf(tmp, sizeof tmp, "%.*g", prec, v);
        if (strtod(tmp, NULL) == v) {
            break;
        }
    }
    if (prec == 17) {
        snprintf(tmp, sizeof tmp, "%.17g", v);
    }
    io_strbuf_puts(sb, tmp);
}

static void print_json_inline(io_strbuf_t *sb, const cJSON *v, size_t limit);

static void print_json_children_inline(io_strbuf_t *sb, const cJSON *v, size_t limit)
{
    const cJSON *c;
    bool obj = cJSON_IsObject(v);
    io_strbuf_puts(sb, obj ? "{" : "[");
    for (c = v->child; c != NULL && sb->len <= limit; c = c->next) {
        if (c != v->child) {
            io_strbuf_puts(sb, ", ");
        }
        if (obj) {
            io_json_put_string(sb, c->string != NULL ? c->string : "");
            io_strbuf_puts(sb, ": ");
        }
        print_json_inline(sb, c, limit);
    }
    io_strbuf_puts(sb, obj ? "}" : "]");
}

/* v on one line.  Stops early (output incomplete) once sb->len > limit: the
 * caller only wants to know whether it fits. */
static void print_json_inline(io_strbuf_t *sb, const cJSON *v, size_t limit)
{
    if (cJSON_IsObject(v) || cJSON_IsArray(v)) {
        print_json_children_inline(sb, v, limit);
    } else if (cJSON_IsString(v)) {
        io_json_put_string(sb, v->valuestring != NULL ? v->valuestring : "");
    } else if (cJSON_IsNumber(v)) {
        io_json_put_number(sb, v->valuedouble);
    } else if (cJSON_IsTrue(v)) {
        io_strbuf_puts(sb, "true");
    } else if (cJSON_IsFalse(v)) {
        io_strbuf_puts(sb, "false");
    } else {
        io_strbuf_puts(sb, "null"); /* null, and cJSON_Raw / invalid items, which a parse never makes */
    }
}

/* v at column col with the given indent: on one line if that fits in
 * IO_JSON_INLINE_WIDTH columns, else one member per line. */
void io_json_put_value(io_strbuf_t *sb, const cJSON *v, int indent, int col)
{
    const cJSON *c;
    bool obj = cJSON_IsObject(v);
    io_strbuf_t one = {0};

    print_json_inline(&one, v, IO_JSON_INLINE_WIDTH);
    if (one.oom) {
        sb->oom = true;
        free(one.buf);
        return;
    }
    if ((!obj && !cJSON_IsArray(v)) || v->child == NULL || (size_t)col + one.len <= IO_JSON_INLINE_WIDTH) {
        if (one.len > 0) {
            io_strbuf_putn(sb, one.buf, one.len);
        }
        free(one.buf);
        return;
    }
    free(one.buf);
    io_strbuf_puts(sb, obj ? "{\n" : "[\n");
    for (c = v->child; c != NULL; c = c->next) {
        size_t start = sb->len;
        sb_indent(sb, indent + 2);
        if (obj) {
            io_json_put_string(sb, c->string != NULL ? c->string : "");
            io_strbuf_puts(sb, ": ");
        }
        io_json_put_value(sb, c, indent + 2, (int)(sb->len - start));
        io_strbuf_puts(sb, c->next != NULL ? ",\n" : "\n");
    }
    sb_indent(sb, indent);
    io_strbuf_puts(sb, obj ? "}" : "]");
}
