#include "gnuplot_plot_writer.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

#include "table/table.h"

extern char** environ;

namespace sinew {

namespace {

// Qualitative colours (Tableau 10, its grey swapped for a dark blue so that no
// curve looks like the grid or the black total). After ten series the colours
// repeat with dashes, then dash-dots, so fifteen or more curves stay apart.
const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#393b79"};
constexpr int kNumColours = sizeof kColours / sizeof kColours[0];
const char* const kDashes[] = {"solid", "(8,4)", "(10,4,2,4)", "(2,3)"};

// A gnuplot double-quoted string: backslash escapes are interpreted there, so
// backslashes and quotes are escaped and line breaks flattened.
std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
        if (c == '\\' || c == '"') q += '\\';
        q += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    }
    return q + "\"";
}

std::string number(double v) {
    if (!std::isfinite(v)) return "NaN";  // gnuplot leaves a gap at an undefined point
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string lowerExtension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string columnList(const Table& t) {
    std::string s;
    for (size_t c = 0; c < t.numColumns(); ++c) s += (c ? ", " : "") + t.column(c).name;
    return s;
}

// A number as people read it: a column stored in radians in degrees.
double shown(const Table& t, size_t r, size_t c) { return t.displayNumber(r, c); }

struct Series {
    std::string label;
    std::vector<std::pair<double, double>> points;  // (x, y), in x order
};

// What gnuplot said and how it ended.
struct RunResult {
    int spawnError = 0;  // errno of a failed spawn (e.g. ENOENT: no such program)
    int status = 0;      // waitpid status
    std::string output;  // its stdout and stderr together
};

// Runs `program` with the script on its standard input. Its output goes to an
// unlinked temporary file rather than a pipe, so that a chatty gnuplot can
// never block while we are still writing the script. Standard input is a
// socket so that a gnuplot that exits early gives EPIPE, not a SIGPIPE that
// would kill the host process.
RunResult runGnuplot(const std::string& program, const std::string& script) {
    RunResult result;
    const char* tmpdir = std::getenv("TMPDIR");
    std::string logName = std::string(tmpdir && *tmpdir ? tmpdir : "/tmp") + "/sinew-gnuplot-XXXXXX";
    const int log = ::mkostemp(&logName[0], O_CLOEXEC);
    if (log < 0) throw std::runtime_error("cannot create a temporary file in " + logName + ": " + std::strerror(errno));
    ::unlink(logName.c_str());
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
        ::close(log);
        throw std::runtime_error(std::string("cannot create a socket for gnuplot: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, sv[1], 0);
    // gnuplot's messages are on stderr; stdout can carry picture bytes (when
    // `set output` fails it draws there), so it goes nowhere.
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, log, 2);
    // -d: ignore ~/.gnuplot and the system init file, so every plot looks the same.
    std::string arg0 = program, arg1 = "-d";
    char* argv[] = {&arg0[0], &arg1[0], nullptr};
    pid_t pid = 0;
    result.spawnError = ::posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(sv[1]);
    if (result.spawnError == 0) {
        const char* p = script.data();
        size_t left = script.size();
        while (left > 0) {
            const ssize_t n = ::send(sv[0], p, left, MSG_NOSIGNAL);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;  // gnuplot has gone; its exit status tells why
            p += n;
            left -= static_cast<size_t>(n);
        }
    }
    ::close(sv[0]);
    if (result.spawnError == 0) {
        while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
        }
        char buf[4096];
        off_t at = 0;
        ssize_t n;
        while ((n = ::pread(log, buf, sizeof buf, at)) > 0 && result.output.size() < 16384) {
            result.output.append(buf, static_cast<size_t>(n));
            at += n;
        }
    }
    ::close(log);
    return result;
}

bool nonEmptyFile(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

// The terminal for the extension, `width` x `height` pixels, drawing to `temp`.
// noenhanced everywhere: muscle and coordinate names have underscores that
// enhanced text would turn into subscripts.
std::string terminal(const std::string& ext, int width, int height, const std::string& temp) {
    std::ostringstream g;
    const std::string size = std::to_string(width) + "," + std::to_string(height);
    if (ext == ".svg") {
        g << "set terminal svg size " << size
          << " fixed noenhanced font \"sans-serif,12\" linewidth 1 background \"#ffffff\"\n";
    } else {
        g << "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n"
             "  set terminal pngcairo size " << size << " noenhanced font \"sans-serif,11\" linewidth 1 background \"#ffffff\"\n"
             "} else {\n"
             "  set terminal png size " << size << " noenhanced\n"
             "}\n";
    }
    g << "set output " << quoted(temp) << "\n";
    return g.str();
}

// Runs the script and renames `temp` to `path`, or removes `temp` and throws
// with gnuplot's messages.
void drawAndRename(const std::string& script, const std::string& temp, const std::string& path,
                   const std::string& where) {
    const char* env = std::getenv("SINEW_GNUPLOT");
    const std::string program = env && *env ? env : "gnuplot";
    RunResult run;
    try {
        run = runGnuplot(program, script);
    } catch (const std::exception& e) {
        throw PluginError(where + e.what());
    }
    std::string problem;
    if (run.spawnError != 0)
        problem = "cannot run " + program + " (" + std::strerror(run.spawnError) +
                  "); install gnuplot (Debian: gnuplot-nox) or set SINEW_GNUPLOT to its path";
    else if (!WIFEXITED(run.status) || WEXITSTATUS(run.status) != 0)
        problem = program + (WIFEXITED(run.status) ? " exited with status " + std::to_string(WEXITSTATUS(run.status))
                                                   : " was killed by signal " + std::to_string(WTERMSIG(run.status)));
    else if (!nonEmptyFile(temp))
        problem = program + " wrote no picture";
    else if (std::rename(temp.c_str(), path.c_str()) != 0)
        problem = "cannot rename " + temp + " to " + path + " (" + std::strerror(errno) + ")";
    if (problem.empty()) return;
    std::remove(temp.c_str());
    while (!run.output.empty() && std::isspace(static_cast<unsigned char>(run.output.back()))) run.output.pop_back();
    throw PluginError(where + problem + (run.output.empty() ? "" : ":\n" + run.output));
}

// A label inside a gnuplot data block: a double-quoted field, where gnuplot
// knows no escapes, so quotes become apostrophes.
std::string dataLabel(const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? '\'' : (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    return q + "\"";
}

// Bar charts (the 1990 paper's Figures 10 and 11): one bar per row, in row
// order, one panel per column, stacked, each labelled below by the category
// text rotated a quarter turn so that forty-odd muscle names stay legible.
std::string barScript(const Table& t, const PlotRequest& req, const std::string& ext, const std::string& temp,
                      const std::string& where) {
    auto column = [&](const std::string& name, const char* role, bool text) {
        const int c = t.findColumn(name);
        if (c < 0)
            throw PluginError(where + "no column '" + name + "' for " + role + " (columns: " + columnList(t) + ")");
        if (t.column(c).isText != text)
            throw PluginError(where + role + " column '" + name + "' holds " + (text ? "numbers, not text" : "text, not numbers"));
        return static_cast<size_t>(c);
    };
    const size_t cCol = column(req.categoryColumn, "the bar labels", true);
    std::vector<PlotRequest::BarPanel> panels = req.barPanels;
    if (panels.empty()) panels.push_back({req.yColumn, req.yLabel});
    std::vector<size_t> yCols;
    for (const auto& p : panels) yCols.push_back(column(p.column, "bars", false));
    const int fCol = req.flagColumn.empty() ? -1 : static_cast<int>(column(req.flagColumn, "the flag", false));
    if (t.numRows() == 0) throw PluginError(where + "the table has no rows");

    size_t longest = 1;
    for (size_t r = 0; r < t.numRows(); ++r) longest = std::max(longest, t.text(r, cCol).size());
    bool anyFlagged = false;
    for (size_t r = 0; fCol >= 0 && r < t.numRows(); ++r) anyFlagged = anyFlagged || t.number(r, fCol) != 0.0;

    // 22 px per bar holds a rotated 11 pt label; each panel gets room below for
    // its labels (about 7 px per character) on top of a 300 px plot area.
    const int n = static_cast<int>(t.numRows());
    const int width = std::max(900, std::min(4000, 200 + 22 * n));
    const int labelRoom = static_cast<int>(std::min<size_t>(longest, 40)) * 7 + 20;
    const int panelHeight = 300 + labelRoom + 40;
    const int height = std::min(4000, 60 + panelHeight * static_cast<int>(panels.size()));

    std::ostringstream g;
    g << terminal(ext, width, height, temp);
    g << "$bars << EOD\n";
    for (size_t r = 0; r < t.numRows(); ++r) {
        g << r + 1;
        for (size_t y : yCols) g << ' ' << number(shown(t, r, y));
        g << ' ' << (fCol >= 0 && t.number(r, fCol) != 0.0 ? 1 : 0) << ' ' << dataLabel(t.text(r, cCol)) << '\n';
    }
    g << "EOD\n";
    const size_t flagField = yCols.size() + 2, labelField = yCols.size() + 3;
    g << "set style fill solid 0.85 border rgb \"#333333\"\n"
         "set boxwidth 0.7\n"
         "set xrange [0.5:" << n << ".5]\n"
         "set xtics rotate by 90 right scale 0 nomirror\n"
         "set ytics nomirror\n"
         "set grid ytics linetype 1 linecolor rgb \"#dddddd\" linewidth 1\n"
         "set xzeroaxis linetype 1 linecolor rgb \"#333333\" linewidth 1\n"
         "set border 3 linewidth 1\n"
         "set offsets 0, 0, graph 0.08, graph 0.08\n"
         // Above the plot area, so it never covers a bar.
         "set key outside top right horizontal reverse Left noenhanced samplen 2 width 2 box linecolor rgb \"#bbbbbb\"\n";
    // Margins in characters, so panels line up whatever their numbers.
    g << "set lmargin 12\nset rmargin 3\n";
    g << "set multiplot layout " << panels.size() << ",1"
      << (req.title.empty() ? std::string() : " title " + quoted(req.title) + " font \",13\"") << "\n";
    for (size_t i = 0; i < panels.size(); ++i) {
        const std::string y = "$" + std::to_string(i + 2);
        const std::string flag = "$" + std::to_string(flagField);
        g << "set ylabel " << quoted(panels[i].label.empty() ? panels[i].column : panels[i].label) << "\n";
        if (i == 1) g << "unset key\n";  // one legend, above the first panel, says it for all
        // The labels come from a plot of their own, at y = 0 in the colour of the
        // zero axis, so that a row with no number (NaN) keeps its label. The bars
        // have one colour in every panel, so that the one legend holds for all.
        g << "plot $bars using 1:(0):xtic(" << labelField << ") with dots linecolor rgb \"#333333\" notitle, \\\n"
          << "     $bars using 1:(" << flag << " == 0 ? " << y << " : NaN) with boxes linecolor rgb \""
          << kColours[0] << "\" " << (anyFlagged && i == 0 ? "title " + quoted(req.otherLabel) : std::string("notitle"));
        if (anyFlagged)
            g << ", \\\n     $bars using 1:(" << flag << " != 0 ? " << y << " : NaN) with boxes linecolor rgb \"#b0b0b0\" "
              << (i == 0 ? "title " + quoted(req.flagLabel.empty() ? req.flagColumn : req.flagLabel) : std::string("notitle"));
        g << "\n";
    }
    g << "unset multiplot\nunset output\n";
    return g.str();
}

}  // namespace

void GnuplotPlotWriter::plot(const Table& t, const PlotRequest& req, const std::string& path) const {
    const std::string where = "cannot plot '" + path + "': ";
    const std::string ext = lowerExtension(path);
    if (ext != ".svg" && ext != ".png")
        throw PluginError(where + "the plot writer draws .svg and .png files, got '" + ext + "'");
    if (req.bars) {
        const std::string temp = path + ".tmp." + std::to_string(::getpid());
        drawAndRename(barScript(t, req, ext, temp, where), temp, path, where);
        return;
    }

    auto numberColumn = [&](const std::string& name, const char* role) {
        const int c = t.findColumn(name);
        if (c < 0)
            throw PluginError(where + "no column '" + name + "' for " + role + " (columns: " + columnList(t) + ")");
        if (t.column(c).isText) throw PluginError(where + role + " column '" + name + "' holds text, not numbers");
        return static_cast<size_t>(c);
    };
    const size_t xCol = numberColumn(req.xColumn, "x");
    const size_t yCol = numberColumn(req.yColumn, "y");
    int sCol = -1;
    if (!req.seriesColumn.empty()) {
        sCol = t.findColumn(req.seriesColumn);
        if (sCol < 0)
            throw PluginError(where + "no series column '" + req.seriesColumn + "' (columns: " + columnList(t) + ")");
    }
    if (t.numRows() == 0) throw PluginError(where + "the table has no rows");

    // One series per distinct value of the series column, in order of first appearance.
    std::vector<Series> series;
    std::map<std::string, size_t> seriesIndex;
    for (size_t r = 0; r < t.numRows(); ++r) {
        std::string key;
        if (sCol >= 0) key = t.column(sCol).isText ? t.text(r, sCol) : number(shown(t, r, sCol));
        auto it = seriesIndex.find(key);
        if (it == seriesIndex.end()) {
            it = seriesIndex.emplace(key, series.size()).first;
            series.push_back({sCol >= 0 ? key : req.yColumn, {}});
        }
        series[it->second].points.emplace_back(shown(t, r, xCol), shown(t, r, yCol));
    }
    for (auto& s : series)
        std::stable_sort(s.points.begin(), s.points.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });

    // The total at each x is the sum of the y of every row at that x: with one
    // row per series and x (a one-coordinate sweep) that is the sum over series;
    // a series with no row at some x adds nothing there.
    std::map<double, double> total;
    if (req.total)
        for (const auto& s : series)
            for (const auto& [x, y] : s.points) total[x] += y;

    const std::string temp = path + ".tmp." + std::to_string(::getpid());
    std::ostringstream g;
    g << terminal(ext, 900, 600, temp);
    if (!req.title.empty()) g << "set title " << quoted(req.title) << "\n";
    g << "set xlabel " << quoted(req.xLabel.empty() ? req.xColumn : req.xLabel) << "\n";
    g << "set ylabel " << quoted(req.yLabel.empty() ? req.yColumn : req.yLabel) << "\n";
    g << "set grid xtics ytics linetype 1 linecolor rgb \"#dddddd\" linewidth 1\n"
         "set xzeroaxis linetype 1 linecolor rgb \"#999999\" linewidth 1\n"
         "set border linewidth 1\n"
         "set autoscale xfix\n"
         "set offsets 0, 0, graph 0.05, graph 0.05\n"
         // Right of the plot area, so it never covers a curve; gnuplot starts a
         // second column when the entries outgrow the height.
         "set key outside right top vertical Left reverse noenhanced samplen 3 spacing 1.2 box linecolor rgb "
         "\"#bbbbbb\"\n";
    for (size_t i = 0; i < series.size(); ++i) {
        g << "$s" << i << " << EOD\n";
        for (const auto& [x, y] : series[i].points) g << number(x) << ' ' << number(y) << '\n';
        g << "EOD\n";
    }
    if (req.total) {
        g << "$total << EOD\n";
        for (const auto& [x, y] : total) g << number(x) << ' ' << number(y) << '\n';
        g << "EOD\n";
    }
    g << "plot ";
    for (size_t i = 0; i < series.size(); ++i) {
        const size_t round = req.coloursPerRound > 0 ? req.coloursPerRound : kNumColours;
        const char* dash = kDashes[(i / round) % (sizeof kDashes / sizeof kDashes[0])];
        g << (i ? ", \\\n     " : "") << "$s" << i << " using 1:2 with "
          << (series[i].points.size() < 2 ? "linespoints pointtype 7 pointsize 0.8" : "lines") << " linewidth 2"
          << " linecolor rgb \"" << kColours[(i % round) % kNumColours] << "\" dashtype " << dash << " title "
          << quoted(series[i].label);
    }
    if (req.total)
        g << (series.empty() ? "" : ", \\\n     ") << "$total using 1:2 with "
          << (total.size() < 2 ? "linespoints pointtype 7 pointsize 1" : "lines")
          << " linewidth 4 linecolor rgb \"#000000\" dashtype solid title " << quoted(req.totalLabel);
    g << "\nunset output\n";

    drawAndRename(g.str(), temp, path, where);
}

}  // namespace sinew
