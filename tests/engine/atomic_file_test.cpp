// Output sets (engine/util/atomic_file): the files of a command appear
// together or not at all, also when the failure comes after the first file.
#include <gtest/gtest.h>

#include <algorithm>
#include <dirent.h>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>

#include "support/command.h"
#include "util/atomic_file.h"

namespace sinew::test {
namespace {

// Every name in a folder, hidden ones (a leftover temporary folder) included.
std::vector<std::string> namesIn(const std::string& dir) {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (const dirent* e = ::readdir(d))
            if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") names.push_back(e->d_name);
        ::closedir(d);
    }
    std::sort(names.begin(), names.end());
    return names;
}

void write(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path);
}

TEST(OutputSet, CommitMovesEveryFileIntoPlaceAndReplacesOldOnes) {
    const std::string dir = tempDir();
    write(dir + "/a.csv", "old a");
    {
        OutputSet set;
        write(set.stage(dir + "/a.csv"), "new a");
        write(set.stage(dir + "/b.csv"), "new b");
        EXPECT_EQ(slurp(dir + "/a.csv"), "old a");  // nothing moves before commit
        EXPECT_FALSE(exists(dir + "/b.csv"));
        set.commit();
    }
    EXPECT_EQ(namesIn(dir), (std::vector<std::string>{"a.csv", "b.csv"}));
    EXPECT_EQ(slurp(dir + "/a.csv"), "new a");
    EXPECT_EQ(slurp(dir + "/b.csv"), "new b");
}

TEST(OutputSet, AWriteFailingAfterTheFirstFileLeavesNothing) {
    const std::string dir = tempDir();
    write(dir + "/a.csv", "old a");
    try {
        OutputSet set;
        set.createFolder(dir + "/run");
        write(set.stage(dir + "/run/states.sto"), "rows");
        write(set.stage(dir + "/b.csv"), "new b");
        throw std::runtime_error("disk full");  // as a writer would on the next file
    } catch (const std::runtime_error&) {
    }
    EXPECT_EQ(namesIn(dir), (std::vector<std::string>{"a.csv"}));  // no run/, no b.csv, no temporary folder
    EXPECT_EQ(slurp(dir + "/a.csv"), "old a");
}

// The second file cannot be moved (a folder is in its way): the first, already
// moved, is taken back and the file it replaced is restored.
TEST(OutputSet, ACommitFailingAfterTheFirstFileRestoresWhatItReplaced) {
    const std::string dir = tempDir();
    write(dir + "/a.csv", "old a");
    ASSERT_EQ(::mkdir((dir + "/b.csv").c_str(), 0755), 0);
    std::string message;
    {
        OutputSet set;
        write(set.stage(dir + "/a.csv"), "new a");
        write(set.stage(dir + "/b.csv"), "new b");
        write(set.stage(dir + "/c.csv"), "new c");
        try {
            set.commit();
        } catch (const std::runtime_error& e) {
            message = e.what();
        }
    }
    EXPECT_NE(message.find(dir + "/b.csv"), std::string::npos) << message;
    EXPECT_EQ(namesIn(dir), (std::vector<std::string>{"a.csv", "b.csv"}));
    EXPECT_EQ(slurp(dir + "/a.csv"), "old a");
    EXPECT_TRUE(namesIn(dir + "/b.csv").empty());
}

TEST(OutputSet, AFolderItMadeGoesAgainWhenTheCommitFails) {
    const std::string dir = tempDir();
    {
        OutputSet set;
        set.createFolder(dir + "/out");
        write(set.stage(dir + "/out/x.csv"), "x");
        write(set.stage(dir + "/y.csv"), "y");
        ASSERT_EQ(::mkdir((dir + "/y.csv").c_str(), 0755), 0);  // in the way at commit time
        EXPECT_THROW(set.commit(), std::runtime_error);
    }
    EXPECT_EQ(namesIn(dir), (std::vector<std::string>{"y.csv"}));
}

// --out a/b/c with a and b missing: made as mkdir -p, and all three go again
// when the set is not committed.
TEST(OutputSet, AFolderIsMadeWithItsMissingParentsAndTheyGoAgainOnFailure) {
    const std::string dir = tempDir();
    {
        OutputSet set;
        set.createFolder(dir + "/a/b/c");
        write(set.stage(dir + "/a/b/c/x.csv"), "x");
        set.commit();
    }
    EXPECT_EQ(slurp(dir + "/a/b/c/x.csv"), "x");
    {
        OutputSet set;
        set.createFolder(dir + "/a/d/e/");  // a exists; d and e are made
        write(set.stage(dir + "/a/d/e/y.csv"), "y");
    }  // not committed
    EXPECT_EQ(namesIn(dir + "/a"), (std::vector<std::string>{"b"}));
    // A file in the way of a parent: named.
    write(dir + "/f", "a file");
    OutputSet set;
    try {
        set.createFolder(dir + "/f/g");
        ADD_FAILURE() << "made a folder under a file";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(dir + "/f/g"), std::string::npos) << e.what();
    }
}

// A writer's error names the file the user asked for, not the staging folder.
TEST(OutputSet, AWritersErrorNamesTheDestination) {
    const std::string dir = tempDir();
    std::string message;
    try {
        OutputSet set;
        set.write(dir + "/a.csv", [](const std::string& path) { throw std::invalid_argument("cannot write " + path); });
    } catch (const std::runtime_error& e) {
        message = e.what();
    }
    EXPECT_EQ(message, "cannot write " + dir + "/a.csv");
    EXPECT_TRUE(namesIn(dir).empty());
}

TEST(OutputSet, AFolderThatCannotHoldTheSetIsNamed) {
    OutputSet set;
    try {
        set.stage("/nonexistent-folder-of-sinew/x.csv");
        FAIL() << "staged into a folder that does not exist";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-folder-of-sinew/x.csv"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sinew::test
