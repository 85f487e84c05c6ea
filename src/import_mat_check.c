/* import_mat_check.c - a level 5 MAT-file's structure checked before matio
 * reads it (import_mat.c).
 *
 * matio trusts the byte counts inside a file: Mat_VarReadNextInfo
 * allocates a dimensions array of (bytes of the dimensions tag) / 4 entries
 * (a mutated export with a tag of 0xff000008 bytes made it ask for 8.5 GB),
 * a cell or struct array of as many matvar pointers as its dimensions
 * multiply to, and it reads a cut file up to the cut as if that were the
 * end.  So every element is walked here first, the way matio will read it,
 * and a file is refused when
 *   - a top-level element runs past the end of the file (a cut file);
 *   - an element inside an array claims more bytes than the array has left,
 *     or a small-format element more than the 4 bytes it can hold;
 *   - a cell or struct claims more members (x fields) than its bytes can
 *     hold (each is an element of at least 8 bytes);
 *   - arrays nest deeper than MAT_NEST_MAX;
 *   - a compressed element does not inflate to the array it claims.
 * Compressed (v7) elements are inflated as a stream and walked as they
 * come: nothing is held but a 16 kB window, and a numeric array is left
 * after its name (matio reads no further before the data are asked for).
 * The walk only moves forward.
 *
 * A level 4 file (five int32 per variable: type, rows, columns, imaginary,
 * name length, then the name and the data) is walked the same way: matio
 * allocates the name's length in Mat_Open (a 23-byte file claimed 1.9 GB)
 * and spent 10 s and 1.5 GB on a 162-byte file claiming 0 x 402657280. */
#include "import.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <zlib.h>

enum { MAT_NEST_MAX = 16, CHUNK = 16384 };
enum { MI_INT32 = 5, MI_UINT32 = 6, MI_MATRIX = 14, MI_COMPRESSED = 15 };
enum { MX_CELL = 1, MX_STRUCT = 2, MX_OBJECT = 3 };

/* a forward-only byte source: the file itself, or one compressed element
 * inflating */
typedef struct src {
    FILE *f;
    int big;
    z_stream *z;
    unsigned char in[CHUNK];
    long long in_left;      /* compressed bytes of the element not yet fed */
    int z_end, z_bad;
} src;

static uint32_t word(const src *s, const unsigned char *b)
{
    return s->big ? (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3]
                  : (uint32_t)b[3] << 24 | (uint32_t)b[2] << 16 | (uint32_t)b[1] << 8 | b[0];
}

/* n bytes into buf (NULL: skipped); 0 when they are all there */
static int src_take(src *s, unsigned char *buf, long long n)
{
    if (!s->z) {
        if (!buf)
            return fseeko(s->f, (off_t)n, SEEK_CUR) == 0 ? 0 : -1;
        return fread(buf, 1, (size_t)n, s->f) == (size_t)n ? 0 : -1;
    }
    unsigned char sink[CHUNK];
    while (n > 0) {
        if (s->z_end || s->z_bad)
            return -1;
        size_t want = n > CHUNK ? CHUNK : (size_t)n;
        s->z->next_out = buf ? buf : sink;
        s->z->avail_out = (uInt)want;
        while (s->z->avail_out > 0 && !s->z_end && !s->z_bad) {
            if (s->z->avail_in == 0 && s->in_left > 0) {
                size_t feed = s->in_left > CHUNK ? CHUNK : (size_t)s->in_left;
                if (fread(s->in, 1, feed, s->f) != feed)
                    return s->z_bad = 1, -1;
                s->in_left -= (long long)feed;
                s->z->next_in = s->in;
                s->z->avail_in = (uInt)feed;
            }
            int rc = inflate(s->z, Z_NO_FLUSH);
            if (rc == Z_STREAM_END)
                s->z_end = 1;
            else if (rc != Z_OK || (s->z->avail_in == 0 && s->in_left == 0 && s->z->avail_out > 0))
                s->z_bad = 1;
        }
        size_t got = want - s->z->avail_out;
        if (got < want)
            return -1;
        if (buf)
            buf += got;
        n -= (long long)got;
    }
    return 0;
}

typedef struct walk {
    const char *path;
    long long at;           /* the top-level variable's byte offset */
    const char *how;        /* "" or " (inflated)" */
    gs_err *e;
} walk;

static int damaged(const walk *w, const char *what, long long claims, long long left)
{
    return gs_fail(w->e, "'%s' is damaged: %s in the variable at byte %lld%s claims %lld bytes, "
                   "its array has %lld left", w->path, what, w->at, w->how, claims, left);
}

/* One element's tag: its type and size, *left less the tag, and *take, the
 * bytes after the tag that the element takes (its data and padding; 0 for
 * a small-format element, whose *size <= 4 bytes are in the tag's second
 * word, copied to small). */
static int element(src *s, const walk *w, long long *left, uint32_t *type, long long *size,
                   long long *take, unsigned char small[4])
{
    unsigned char tag[8];
    if (*left < 8)
        return damaged(w, "an element", 8, *left);
    if (src_take(s, tag, 8) != 0)
        return gs_fail(w->e, "'%s' is damaged: the variable at byte %lld%s ends inside an element",
                       w->path, w->at, w->how);
    *left -= 8;
    uint32_t w0 = word(s, tag), w1 = word(s, tag + 4);
    if (w0 >> 16) {        /* small data element: size and type in the first word */
        *type = w0 & 0xffff;
        *size = w0 >> 16;
        *take = 0;
        if ((w0 >> 16) > 4)
            return gs_fail(w->e, "'%s' is damaged: a small data element in the variable at byte %lld%s "
                           "claims %u bytes, its tag holds at most 4", w->path, w->at, w->how, w0 >> 16);
        memcpy(small, tag + 4, 4);
        return GS_OK;
    }
    *type = w0;
    *size = w1;
    if (*size > *left)
        return damaged(w, "an element", *size, *left);
    /* padded to 8 bytes, but the padding may be missing at an array's end */
    long long padded = (*size + 7) & ~7LL;
    *take = padded < *left ? padded : *left;
    *left -= *take;
    return GS_OK;
}

/* an element's data: the first min(take, n) bytes into buf (NULL: none),
 * the rest skipped */
static int body(src *s, const walk *w, long long take, unsigned char *buf, long long n)
{
    long long keep = buf ? (take < n ? take : n) : 0;
    if ((keep && src_take(s, buf, keep) != 0) || (take > keep && src_take(s, NULL, take - keep) != 0))
        return gs_fail(w->e, "'%s' is damaged: the variable at byte %lld%s ends inside an element",
                       w->path, w->at, w->how);
    return GS_OK;
}

/* the number of members a cell or struct array's dimensions multiply to,
 * or -1 past any file's size */
static long long members(src *s, const unsigned char *dims, long long bytes)
{
    long long n = 1;
    for (long long i = 0; i + 4 <= bytes; i += 4) {
        int32_t d = (int32_t)word(s, dims + i);
        if (d < 0 || (d > 0 && n > (1LL << 40) / d))
            return -1;
        n *= d;
    }
    return n;
}

/* The body of an array element (after its 8-byte tag), `size` bytes:
 * array flags, dimensions, name, then what its class holds. */
static int walk_array(src *s, const walk *w, long long size, int depth)
{
    if (size == 0)
        return GS_OK;       /* an empty array (a cell's empty member) */
    if (depth > MAT_NEST_MAX)
        return gs_fail(w->e, "'%s' is damaged: the variable at byte %lld%s nests arrays deeper than %d",
                       w->path, w->at, w->how, MAT_NEST_MAX);
    long long left = size, n, take;
    uint32_t type;
    unsigned char small[4], flags[8] = { 0 }, dims[64];
    /* the array flags: the class in the low byte of the first word */
    if (element(s, w, &left, &type, &n, &take, small) != GS_OK || body(s, w, take, flags, 8) != GS_OK)
        return GS_ERR;
    int klass = type == MI_UINT32 && n == 8 ? (int)(word(s, flags) & 0xff) : 0;
    /* the dimensions: matio allocates bytes / 4 of them (the tag's size is
     * checked against the array's above) */
    if (element(s, w, &left, &type, &n, &take, small) != GS_OK || body(s, w, take, dims, sizeof dims) != GS_OK)
        return GS_ERR;
    if (!take)
        memcpy(dims, small, 4);
    long long count = n <= (long long)sizeof dims ? members(s, dims, n) : -1;
    /* the name */
    if (element(s, w, &left, &type, &n, &take, small) != GS_OK || body(s, w, take, NULL, 0) != GS_OK)
        return GS_ERR;
    if (klass != MX_CELL && klass != MX_STRUCT && klass != MX_OBJECT)
        /* numeric, text or sparse: matio reads its data, by its dimensions,
         * only when asked for (count_of against the file's size, in
         * import_mat.c); the rest is skipped to reach a sibling, and at the
         * top the caller moves on by itself */
        return depth == 0 ? GS_OK : body(s, w, left, NULL, 0);
    long long fields = 1;
    if (klass == MX_OBJECT &&   /* its class name */
        (element(s, w, &left, &type, &n, &take, small) != GS_OK || body(s, w, take, NULL, 0) != GS_OK))
        return GS_ERR;
    if (klass != MX_CELL) {     /* the field names' length, then the names */
        unsigned char len_data[8] = { 0 };
        if (element(s, w, &left, &type, &n, &take, small) != GS_OK || body(s, w, take, len_data, 8) != GS_OK)
            return GS_ERR;
        long long len = word(s, take ? len_data : small);
        if (element(s, w, &left, &type, &n, &take, small) != GS_OK || body(s, w, take, NULL, 0) != GS_OK)
            return GS_ERR;
        fields = len > 0 ? n / len : 0;
    }
    if (count < 0 || (fields > 0 && count > (left / 8) / fields))
        return gs_fail(w->e, "'%s' is damaged: the %s at byte %lld%s claims more members than its %lld bytes "
                       "can hold", w->path, klass == MX_CELL ? "cell array" : "struct", w->at, w->how, left);
    while (left > 0) {
        if (element(s, w, &left, &type, &n, &take, small) != GS_OK)
            return GS_ERR;
        if (type == MI_MATRIX && take > 0) {
            if (walk_array(s, w, n, depth + 1) != GS_OK || body(s, w, take - n, NULL, 0) != GS_OK)
                return GS_ERR;
        } else if (body(s, w, take, NULL, 0) != GS_OK)
            return GS_ERR;
    }
    return GS_OK;
}

/* A compressed top-level element of `bytes` bytes: inflated, it must be one
 * array element, walked as such. */
static int walk_compressed(src *s, walk *w, long long bytes)
{
    z_stream z;
    memset(&z, 0, sizeof z);
    if (inflateInit(&z) != Z_OK)
        return gs_fail(w->e, "out of memory");
    s->z = &z;
    s->in_left = bytes;
    s->z_end = s->z_bad = 0;
    w->how = " (inflated)";
    unsigned char tag[8];
    int rc;
    if (src_take(s, tag, 8) != 0)
        rc = gs_fail(w->e, "'%s' is damaged: the compressed variable at byte %lld does not inflate",
                     w->path, w->at);
    else if (word(s, tag) != MI_MATRIX)
        rc = GS_OK;         /* not an array: matio skips it */
    else {
        long long size = word(s, tag + 4);
        rc = walk_array(s, w, size, 0);
        if (rc != GS_OK && s->z_bad)
            rc = gs_fail(w->e, "'%s' is damaged: the compressed variable at byte %lld does not inflate",
                         w->path, w->at);
    }
    inflateEnd(&z);
    s->z = NULL;
    w->how = "";
    return rc;
}

/* the bytes of one value of a level 4 type's precision digit P */
static const int v4_size[6] = {8, 4, 4, 2, 2, 1};

static uint32_t v4_word(const unsigned char *b, int big)
{
    return big ? (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3]
               : (uint32_t)b[3] << 24 | (uint32_t)b[2] << 16 | (uint32_t)b[1] << 8 | b[0];
}

/* A level 4 type MOPT: M the byte order (0, 1), O 0, P the precision
 * (0..5), T the kind (0 numeric, 1 text, 2 sparse). */
static int v4_type_ok(uint32_t t)
{
    return t <= 1052 && (t / 100) % 10 == 0 && (t / 10) % 10 <= 5 && t % 10 <= 2;
}

/* The type word as matio reads it: as written, else byte-swapped when
 * that is over 4052; UINT32_MAX when neither is a type. */
static uint32_t v4_type(const unsigned char *b)
{
    uint32_t le = v4_word(b, 0), be = v4_word(b, 1);
    return le <= 4052 ? le : be <= 4052 ? be : UINT32_MAX;
}

static int v4_check(FILE *f, const char *path, long long size, gs_err *e)
{
    unsigned char h[20];
    if (fseeko(f, 0, SEEK_SET) != 0 || fread(h, 1, 20, f) != 20 || !v4_type_ok(v4_type(h)))
        return GS_OK;       /* not a level 4 file either: matio says so */
    for (long long p = 0; p + 20 <= size; ) {
        if (fseeko(f, (off_t)p, SEEK_SET) != 0 || fread(h, 1, 20, f) != 20)
            break;
        uint32_t type = v4_type(h);
        if (!v4_type_ok(type))
            return gs_fail(e, "'%s' is damaged: its MAT v4 variable at byte %lld has no level 4 type", path, p);
        /* the other four words in the byte order the type's M digit says
         * (matio's rule), whichever order the type itself read in */
        int big = type / 1000 == 1;
        uint32_t w[5];
        for (int i = 0; i < 5; i++)
            w[i] = v4_word(h + 4 * i, big);
        w[0] = type;
        long long left = size - p - 20;
        if ((long long)w[4] > left)
            return p == 0 ? gs_fail(e, "'%s' is damaged: its MAT v4 header names a variable of %u bytes, the file "
                                    "has %lld", path, (unsigned)w[4], size)
                          : gs_fail(e, "'%s' is damaged: its MAT v4 variable at byte %lld has a name of %u bytes, "
                                    "the file has %lld left", path, p, (unsigned)w[4], left);
        left -= w[4];
        /* each dimension of a real matrix is within the file, and its
         * values (twice over when complex) are there */
        int per = v4_size[(w[0] / 10) % 10] * (w[3] ? 2 : 1);
        unsigned long long values = (unsigned long long)w[1] * w[2];  /* < 2^64: both are uint32 */
        long long bytes = values <= (unsigned long long)left ? (long long)values * per : left + 1;
        if ((long long)w[1] > size || (long long)w[2] > size || bytes > left)
            return gs_fail(e, "'%s' is damaged: its MAT v4 variable at byte %lld claims %u x %u values, the file has "
                           "%lld bytes left", path, p, (unsigned)w[1], (unsigned)w[2], left);
        p += 20 + w[4] + bytes;
    }
    return GS_OK;
}

int import_mat_check(const char *path, gs_err *e)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return GS_OK;       /* matio says why */
    unsigned char h[128];
    /* level 5 as matio tells it: version 0x0100 and the endian mark at
     * bytes 124..127 (the descriptive text before them is free: gearscope's
     * own exports say "gearscope ... export") */
    int got = fread(h, 1, 128, f) == 128;
    int big = got && h[124] == 0x01 && h[125] == 0x00 && h[126] == 'M' && h[127] == 'I';
    int little = got && h[124] == 0x00 && h[125] == 0x01 && h[126] == 'I' && h[127] == 'M';
    int rc = GS_OK;
    if ((little || big) && fseeko(f, 0, SEEK_END) == 0) {
        src s = { .f = f, .big = big };
        walk w = { .path = path, .how = "", .e = e };
        long long size = ftello(f), p = 128;
        unsigned char tag[8];
        while (p + 8 <= size && rc == GS_OK) {
            if (fseeko(f, (off_t)p, SEEK_SET) != 0 || fread(tag, 1, 8, f) != 8)
                break;
            uint32_t type = word(&s, tag), bytes = word(&s, tag + 4);
            if (type == 0 && bytes == 0)     /* padding at the end */
                break;
            long long end = p + 8 + (long long)bytes;
            if (end > size) {
                rc = gs_fail(e, "'%s' is truncated: the variable at byte %lld runs to byte %lld, the file has %lld",
                             path, p, end, size);
                break;
            }
            w.at = p;
            if (type == MI_MATRIX)
                rc = walk_array(&s, &w, bytes, 0);
            else if (type == MI_COMPRESSED)
                rc = walk_compressed(&s, &w, bytes);
            p = type == MI_COMPRESSED ? end : p + 8 + (((long long)bytes + 7) & ~7LL);
        }
    } else if (!got || !((h[124] == 0x02 && h[125] == 0x00 && h[126] == 'M' && h[127] == 'I') ||
                         (h[124] == 0x00 && h[125] == 0x02 && h[126] == 'I' && h[127] == 'M'))) {
        /* not level 5 nor 7.3 (HDF5, version 0x0200 in the same header):
         * level 4, if anything, as matio tries next */
        long long size = fseeko(f, 0, SEEK_END) == 0 ? ftello(f) : 0;
        rc = v4_check(f, path, size, e);
    }
    fclose(f);
    return rc;
}
