#include "util/xml_text.h"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "spec/model_error.h"

namespace sinew {

namespace {

int lineAt(const std::string& text, size_t at) {
    int line = 1;
    for (size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
    return line;
}

std::string hexByte(unsigned char c) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "0x%02X", c);
    return buffer;
}

// Length of the UTF-8 sequence at `at`, 0 if it is not one (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF).
size_t utf8Sequence(const std::string& s, size_t at) {
    const auto b = [&](size_t k) { return at + k < s.size() ? static_cast<unsigned char>(s[at + k]) : 0u; };
    const unsigned c = b(0);
    const auto cont = [&](size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) { return b(k) >= lo && b(k) <= hi; };
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
    if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
    if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;
    if (c >= 0xE1 && c <= 0xEF) return cont(1) && cont(2) ? 3 : 0;
    if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
    if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
    if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
    return 0;
}

void appendUtf8(std::string& out, unsigned code) {
    if (code < 0x80) {
        out += static_cast<char>(code);
    } else if (code < 0x800) {
        out += static_cast<char>(0xC0 | (code >> 6));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
        out += static_cast<char>(0xE0 | (code >> 12));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    }
}

// Windows-1252 to UTF-8: 0xA0-0xFF are ISO-8859-1 (the same code points);
// 0x80-0x9F are Windows' punctuation (the en dash 0x96 of OpenSim's examples);
// its five unassigned bytes become U+FFFD.
std::string fromWindows1252(const std::string& bytes) {
    static const unsigned k80[32] = {0x20AC, 0xFFFD, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021,
                                     0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0xFFFD, 0x017D, 0xFFFD,
                                     0xFFFD, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014,
                                     0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0xFFFD, 0x017E, 0x0178};
    std::string out;
    out.reserve(bytes.size() + bytes.size() / 8);
    for (char ch : bytes) {
        const unsigned c = static_cast<unsigned char>(ch);
        appendUtf8(out, c >= 0x80 && c < 0xA0 ? k80[c - 0x80] : c);
    }
    return out;
}

bool startsWith(const std::string& s, size_t at, const char* prefix) {
    return s.compare(at, std::strlen(prefix), prefix) == 0;
}

// Markup that neither TinyXML nor tinyxml2 reads as XML means it: a DTD's
// internal subset (TinyXML ends the DOCTYPE at its first '>' and loses the
// root element; tinyxml2 skips it) and the entities declared there (both keep
// "&name;" as text, or garble it). Comments, CDATA and processing instructions
// are skipped: an '&' there is text.
void checkMarkup(const std::string& text, const std::string& path, const std::string& kind) {
    static const char* const kPredefined[] = {"amp", "lt", "gt", "quot", "apos"};
    size_t i = 0;
    const auto skipTo = [&](const char* end) {
        const size_t at = text.find(end, i);
        i = at == std::string::npos ? text.size() : at + std::strlen(end);
    };
    while (i < text.size()) {
        if (text[i] == '<') {
            if (startsWith(text, i, "<!--")) {
                skipTo("-->");
            } else if (startsWith(text, i, "<![CDATA[")) {
                skipTo("]]>");
            } else if (startsWith(text, i, "<?")) {
                skipTo("?>");
            } else if (startsWith(text, i, "<!DOCTYPE")) {
                // The first '[' or '>' outside a quoted system or public literal.
                size_t open = i;
                for (char quote = 0; open < text.size(); ++open) {
                    if (quote) quote = text[open] == quote ? 0 : quote;
                    else if (text[open] == '"' || text[open] == '\'') quote = text[open];
                    else if (text[open] == '[' || text[open] == '>') break;
                }
                if (open < text.size() && text[open] == '[')
                    throw ModelError({path, lineAt(text, i)}, "<!DOCTYPE>",
                                     "a document type declaration with an internal subset ([...]): Sinew's " +
                                         kind + " reader reads no DTD, so the entities and defaults declared "
                                         "there would be lost; write their values in place and remove the "
                                         "<!DOCTYPE>");
                i = open + 1;
            } else {
                ++i;
            }
        } else if (text[i] == '&' && i + 1 < text.size() && text[i + 1] != '#') {
            size_t end = i + 1;
            while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_' ||
                                         text[end] == '-' || text[end] == '.' || text[end] == ':'))
                ++end;
            const std::string name = text.substr(i + 1, end - i - 1);
            bool known = false;
            for (const char* p : kPredefined) known = known || name == p;
            // A bare '&' (no name, or no ';') is left to the XML parser.
            if (!name.empty() && end < text.size() && text[end] == ';' && !known)
                throw ModelError({path, lineAt(text, i)}, "entity '&" + name + ";'",
                                 "XML defines only &amp; &lt; &gt; &quot; &apos; (and &#...; character references), "
                                 "and Sinew's " + kind + " reader reads no DTD that could declare '&" + name +
                                     ";': write its value in place");
            i = end;
        } else {
            ++i;
        }
    }
}

}  // namespace

XmlText readXmlText(const std::string& path, const std::string& kind) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ModelError({path, 0}, "", "cannot open the " + kind + " file");
    std::stringstream ss;
    ss << in.rdbuf();
    return checkXmlText(ss.str(), path, kind);
}

XmlText checkXmlText(const std::string& bytes, const std::string& path, const std::string& kind) {
    const auto refuse = [&](size_t at, const std::string& message) {
        throw ModelError({path, lineAt(bytes, at)}, "", message);
    };
    // UTF-16 and UTF-32 (with a byte-order mark, or "<" padded with zeros): XML
    // allows them, tinyxml2 and TinyXML do not read them.
    if (startsWith(bytes, 0, "\xFF\xFE") || startsWith(bytes, 0, "\xFE\xFF") ||
        (bytes.size() >= 2 && ((bytes[0] == '<' && bytes[1] == '\0') || (bytes[0] == '\0' && bytes[1] == '<'))))
        refuse(0, "the file is UTF-16 or UTF-32 text; Sinew reads " + kind + " files in UTF-8: save it as UTF-8");
    size_t start = startsWith(bytes, 0, "\xEF\xBB\xBF") ? 3 : 0;  // UTF-8 byte-order mark
    if (bytes.find_first_not_of(" \t\r\n", start) == std::string::npos)
        refuse(0, "the file is empty: " + kind + " files are XML text");
    size_t firstNotUtf8 = std::string::npos;
    for (size_t i = start; i < bytes.size();) {
        const unsigned char c = static_cast<unsigned char>(bytes[i]);
        // XML 1.0 (section 2.2) allows tab, line feed and carriage return, no
        // other control character: a file with one is not text.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
            refuse(i, "the file holds the control byte " + hexByte(c) + ", which XML text cannot hold: a binary file, not " +
                          kind + " XML");
        const size_t n = utf8Sequence(bytes, i);
        if (n == 0 && firstNotUtf8 == std::string::npos) firstNotUtf8 = i;
        i += n ? n : 1;
    }
    XmlText out;
    if (firstNotUtf8 == std::string::npos) {
        out.text = bytes;
    } else {
        out.text = fromWindows1252(bytes);
        out.warnings.push_back({{path, lineAt(bytes, firstNotUtf8)}, "",
                                "the byte " + hexByte(static_cast<unsigned char>(bytes[firstNotUtf8])) +
                                    " is not UTF-8: the file is read as Windows-1252 (Latin-1); save it as UTF-8"});
    }
    checkMarkup(out.text, path, kind);
    return out;
}

}  // namespace sinew
